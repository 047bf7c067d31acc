#include "init/init.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>

#include "session/model_fit.h"
#include "core/input_file.h"
#include "init/draft.h"
#include "session/session.h"
#include "session/submission_files.h"

namespace grader::init {

namespace fs = std::filesystem;
using spec::Role;

namespace {

// The version and profile the file's #version line names; 330 core when it names none the
// grader compiles (the front end then says what to write).
spec::GlslVersion version_of(const std::string& text) {
  static const std::regex directive(R"((?:^|\n)\s*#\s*version\s+(\d+)\s*(\w*))");
  std::smatch m;
  spec::GlslVersion glsl;
  if (!std::regex_search(text, m, directive)) return glsl;
  const int number = std::atoi(m[1].str().c_str());
  const std::string profile = m[2];
  if (profile == "es" && number == 300) return {300, true, {}};
  if (number >= 330 && number <= 450 && number % 10 == 0 && number != 340 && number != 350 && number != 360 &&
      number != 370 && number != 380 && number != 390)
    glsl.number = number;
  return glsl;
}

// A task's name from a file's folder ("reference/phong/phong_vert.glsl" -> "phong").
std::string default_name(const std::string& vertex) {
  const fs::path folder = fs::absolute(vertex).parent_path();
  std::string name = folder.filename().string();
  if (name.empty() || name == "." || name == "reference") name = fs::path(vertex).stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '-';
  return name.empty() ? "task" : name;
}

Result<std::string> read_shader(const std::string& path) {
  return read_input_file(path, runner::kMaxShaderBytes, "shader file");
}

Result<void> write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return fail("cannot write " + path.string());
  return {};
}

// The spaces the guessed matrices can light in: view space needs the model-view matrix (or
// the model and view apart), world space the model matrix.
std::vector<spec::Space> spaces(const Guesses& g) {
  std::vector<spec::Space> out;
  const bool view = g.has(Role::model_view) || (g.has(Role::model) && g.has(Role::view));
  const bool world = g.has(Role::model);
  if (g.has(Role::camera_position) && world) out.push_back(spec::Space::world);
  if (view) out.push_back(spec::Space::view);
  if (world && std::find(out.begin(), out.end(), spec::Space::world) == out.end()) out.push_back(spec::Space::world);
  if (out.empty()) out.push_back(spec::Space::view);
  return out;
}

// Every model the guessed roles allow, the declared defaults first.
std::vector<runner::ModelCandidate> models(const Guesses& g, const TermChoice& terms, bool headlight_light) {
  auto has = [&](spec::Term t) { return std::find(terms.terms.begin(), terms.terms.end(), t) != terms.terms.end(); };
  std::vector<runner::ModelCandidate> out;
  // The ambient term is lit by each light when the lights have an ambient intensity; with one
  // light colour it may be (the lecture's a L) or not (a framework's `ambient + emission + the
  // lights`): both are tried, the likelier first.
  const bool coloured = g.has(Role::light_colour) ||
                        std::find(terms.constants.begin(), terms.constants.end(), Role::light_colour) !=
                            terms.constants.end();
  std::vector<bool> ambient_ways = {g.has(Role::light_ambient) || coloured};
  if (has(spec::Term::ambient) && coloured && !g.has(Role::light_ambient)) ambient_ways.push_back(false);
  if (headlight_light && has(spec::Term::diffuse) && terms.terms.size() == 1) {
    spec::Model m;
    m.headlight = true;
    out.push_back({m, terms.terms});
  }
  const bool attenuated = std::any_of(g.slots.begin(), g.slots.end(), [](const SlotKinds& k) { return k.attenuated; });
  for (bool ambient_per_light : ambient_ways)
  for (spec::Shading shading : {spec::Shading::fragment, spec::Shading::vertex, spec::Shading::face})
    for (bool gated : {true, false})
      for (spec::Highlight highlight : {spec::Highlight::phong, spec::Highlight::blinn})
        for (bool attenuation : {attenuated, !attenuated})
          for (bool ambient_attenuated : {false, true}) {
            if (!has(spec::Term::specular) && (!gated || highlight == spec::Highlight::blinn)) continue;
            if (!attenuated && attenuation) continue;
            if (ambient_attenuated && (!attenuation || !has(spec::Term::ambient) || !ambient_per_light)) continue;
            spec::Model m;
            m.shading = shading;
            m.highlight_gated = gated;
            m.highlight = highlight;
            m.attenuation = attenuation;
            m.ambient_attenuated = ambient_attenuated;
            m.ambient_per_light = ambient_per_light;
            out.push_back({m, terms.terms});
          }
  return out;
}

std::string space_word(spec::Space s) { return s == spec::Space::view ? "view space" : "world space"; }

struct Trial {
  Draft draft;
  runner::ModelFit fit;
};

}  // namespace

Result<InitOutcome> init_task(const InitRequest& request) {
  InitOutcome outcome;
  Result<std::string> vertex = read_shader(request.vertex);
  if (!vertex) return std::unexpected(vertex.error());
  Result<std::string> fragment = read_shader(request.fragment);
  if (!fragment) return std::unexpected(fragment.error());
  const spec::GlslVersion glsl = version_of(*vertex);
  const std::string vertex_name = fs::path(request.vertex).filename().string();
  const std::string fragment_name = fs::path(request.fragment).filename().string();
  if (vertex_name == fragment_name)
    return fail("the vertex and fragment files are both named '" + vertex_name +
                "': a task tells its stages apart by file name, so rename one");
  const frontend::Analysis analysis = frontend::analyze({vertex_name, *vertex}, {fragment_name, *fragment}, glsl);
  if (!analysis.linked) {
    std::string log;
    for (const Diagnostic& d : analysis.diagnostics)
      if (d.severity == Severity::error) log += "\n  " + format_location(d.where) + ": " + d.message;
    return fail("the reference shaders do not compile and link, so there is nothing to read:" + log);
  }
  outcome.guesses = guess(analysis);
  const Guesses& g = outcome.guesses;

  const std::string name = request.name.empty() ? default_name(request.vertex) : request.name;
  const fs::path folder = request.out_dir.empty() ? fs::path(name) : fs::path(request.out_dir);
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_empty(folder, ec))
    return fail("'" + folder.string() + "' exists and is not empty: grader init writes a new task folder and "
                "overwrites nothing; name another with --out, or remove it");
  fs::create_directories(folder / "reference", ec);
  if (ec) return fail("cannot make the folder '" + (folder / "reference").string() + "': " + ec.message());
  if (auto w = write_file(folder / "reference" / vertex_name, *vertex); !w) return std::unexpected(w.error());
  if (auto w = write_file(folder / "reference" / fragment_name, *fragment); !w) return std::unexpected(w.error());
  outcome.folder = folder.string();
  outcome.task_file = (folder / "task.toml").string();

  // No uniform places a light: it sits at the camera (or the model has none).
  const bool headlight_light = !g.has(Role::light_position) && !g.has(Role::light_direction) &&
                               !g.has(Role::spot_direction) &&
                               (g.has(Role::kd) || g.has(Role::ks) || !g.has(Role::light_ambient));
  std::vector<Trial> trials;
  std::string first_problem, first_text;
  for (spec::Space space : spaces(g))
    for (const TermChoice& terms : term_choices(g, headlight_light)) {
      // Field by field: GCC 12 at -O3 takes a braced {} for the model as uninitialized.
      Draft draft;
      draft.name = name;
      draft.vertex_file = vertex_name;
      draft.fragment_file = fragment_name;
      draft.glsl = glsl;
      draft.space = space;
      draft.terms = terms.terms;
      draft.constants = terms.constants;
      draft.headlight_light = headlight_light;
      draft.model.attenuation = std::any_of(g.slots.begin(), g.slots.end(), [](const SlotKinds& k) { return k.attenuated; });
      const std::vector<runner::ModelCandidate> candidates = models(g, terms, headlight_light);
      draft.model.ambient_per_light = candidates.front().model.ambient_per_light;
      const std::string text = task_text(g, draft);
      Result<spec::Task> task = spec::parse_task(text, outcome.task_file);
      if (!task) {
        if (first_problem.empty()) {
          first_problem = format_problem(task.error());
          first_text = text;
        }
        continue;
      }
      auto session = runner::Session::open(*task, request.options);
      if (!session) {
        if (first_problem.empty()) first_problem = format_problem(session.error());
        continue;
      }
      Result<std::vector<runner::ModelFit>> fits = runner::fit_models(*task, **session, candidates);
      if (!fits) return std::unexpected(fits.error());
      for (const runner::ModelFit& fit : *fits) {
        Draft d = draft;
        d.model = fit.candidate.model;
        d.terms = fit.candidate.terms;
        trials.push_back({d, fit});
      }
    }
  // The draft that would not open is left for the instructor to correct by hand.
  if (trials.empty()) {
    std::string guessed;
    for (const UniformGuess& u : g.uniforms)
      guessed += "\n  " + u.name + " (" + u.type + "): " +
                 (u.role ? std::string(spec::role_info(*u.role).name) : std::string("could not guess"));
    if (!first_text.empty()) (void)write_file(outcome.task_file, first_text);
    return fail("the task drafted from these guesses does not open:\n  " + first_problem + "\nThe guesses:" +
                guessed + "\nCorrect the draft in " + outcome.task_file +
                " (docs/tasks.md section 5 lists the roles), then run `grader verify " + outcome.folder + "`");
  }
  // Fewest disagreeing setups, then the smallest worst share; the earlier (the defaults) on a tie.
  std::stable_sort(trials.begin(), trials.end(), [](const Trial& a, const Trial& b) {
    if (a.fit.disagreeing != b.fit.disagreeing) return a.fit.disagreeing < b.fit.disagreeing;
    return a.fit.worst < b.fit.worst - 1e-9;
  });
  for (const Trial& t : trials)
    outcome.tried.push_back({space_word(t.draft.space) + ", " + runner::describe_model(t.draft.model, t.draft.terms),
                             t.fit.setups, t.fit.disagreeing, t.fit.worst, spec::setup_label(t.fit.worst_setup)});
  Draft chosen = trials.front().draft;
  outcome.agreed = trials.front().fit.agrees();
  const std::size_t agreeing = static_cast<std::size_t>(
      std::count_if(trials.begin(), trials.end(), [](const Trial& t) { return t.fit.agrees(); }));
  chosen.model_note =
      outcome.agreed
          ? "The CPU oracle agrees with the reference in every setup with this model (" +
                std::to_string(agreeing) + " of the " + std::to_string(trials.size()) + " models tried " +
                (agreeing == 1 ? "agrees" : "agree: the battery shows no difference between them") + ")."
          : "No model tried agrees with the reference in every setup: this one disagrees in " +
                std::to_string(trials.front().fit.disagreeing) + " of " + std::to_string(trials.front().fit.setups) +
                " (worst " + spec::setup_label(trials.front().fit.worst_setup) + ").";
  const std::string text = task_text(g, chosen);
  if (auto w = write_file(outcome.task_file, text); !w) return std::unexpected(w.error());

  Result<spec::Task> task = spec::load_task(outcome.task_file);
  if (!task) return std::unexpected(task.error());
  Result<runner::TaskVerification> verified = runner::verify_task(*task, {}, request.options, {});
  if (!verified) return std::unexpected(verified.error());
  outcome.verification = std::move(*verified);
  outcome.verified = outcome.verification.ok();
  return outcome;
}

}  // namespace grader::init
