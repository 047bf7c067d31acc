// One submission's grading session (session.h): the executor that runs read, compile,
// interface, build, render, judge, diagnose and images, a step each, then builds the report once.
// One thing, in the order a submission goes through it.
#include "session/session.h"

#include <algorithm>
#include <chrono>
#include <future>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>

#include "core/heap.h"
#include "core/serial_jobs.h"
#include "core/stage_times.h"
#include "frontend/frontend.h"
#include "frontend/interface.h"
#include "judge/diagnose.h"
#include "judge/judge.h"
#include "report/html.h"
#include "report/images.h"
#include "report/score.h"
#include "session/free_exponent.h"
#include "session/submission_files.h"
#include "session/task_digest.h"
#include "session/unfinished.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

std::vector<Diagnostic> driver_diagnostics(const engine::ProgramBuild& build, const std::string& vertex_name,
                                           const std::string& fragment_name) {
  std::vector<Diagnostic> out;
  auto add = [&](const std::string& log, const char* stage, const std::string& file) {
    for (Diagnostic& d : frontend::parse_driver_log(log, stage, file)) out.push_back(std::move(d));
  };
  if (!build.vertex_compiled) add(build.vertex_log, "vertex", vertex_name);
  if (!build.fragment_compiled) add(build.fragment_log, "fragment", fragment_name);
  if (build.vertex_compiled && build.fragment_compiled && !build.linked) add(build.link_log, "link", "");
  return out;
}

// The images the HTML report shows (report/html.h): the whole picture and each wrong term
// alone, where each wrong term shows most and in the scenes the error findings name; the whole
// picture of the first setup when nothing is wrong, so there is a picture to compare.
report::ImageOptions shown_images(const judge::Judgement& judgement, const std::vector<Finding>& findings,
                                  const std::vector<judge::SetupJudgement>& setups) {
  report::ImageOptions out;
  auto add = [](auto& list, const auto& given) {
    const typename std::decay_t<decltype(list)>::value_type item(given);
    if (!item.empty() && std::find(list.begin(), list.end(), item) == list.end()) list.push_back(item);
  };
  add(out.passes, "full");
  for (const judge::TermVerdict& term : judgement.terms)
    if (term.status == TermStatus::wrong) {
      add(out.setups, term.worst_setup);
      add(out.passes, spec::term_name(term.term));
    }
  for (const Finding& finding : findings)
    if (finding.severity == Severity::error) {
      add(out.setups, finding.scene);
      if (finding.term) add(out.passes, spec::term_name(*finding.term));
    }
  if (out.setups.empty() && !setups.empty()) add(out.setups, setups.front().name);
  return out;
}

}  // namespace

struct Session::Grading {
  Submission submission;
  report::RenderSink* images = nullptr;  // where write_images puts them; none when null
  std::optional<plan::TermScale> scale;  // check_scaled's
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  // read_files
  std::string names[2];    // the files as diagnostics name them
  std::string sources[2];  // as read
  std::vector<SourceFile> files;
  // compile, check_interface
  frontend::Analysis analysis;  // glslang's, of both stages
  std::vector<Diagnostic> diagnostics;
  std::vector<Finding> findings;  // the interface's, the judgement's, the images'
  std::string color_output;
  std::vector<frontend::UnsetUniform> unset;  // used, but neither declared nor fixed by the task
  // build
  int program = -1;
  // render_and_judge
  std::vector<judge::SetupRenders> renders;
  std::vector<judge::SetupJudgement> setups;
  std::optional<judge::Judgement> judgement;
  // write_images
  std::vector<spec::SetupName> imaged_setups;
  std::vector<std::pair<spec::SetupName, std::string>> imaged_passes;
  Verdict verdict = Verdict::fail;
};

Result<std::unique_ptr<Session>> Session::open(const spec::Task& task, const CheckOptions& options) {
  tune_heap();  // core/heap.h: llvmpipe's per-draw memory kept, huge pages
  std::unique_ptr<Session> session(new Session(task, options));
  session->task_digest_ = runner::task_digest(task);
  const int size = options.resolution > 0 ? options.resolution : task.resolution;
  // glslang's first parse in a process (its built-in symbol tables, some 30 ms) is the
  // reference's, and needs no GL: it runs on a thread of its own while the GL context is made
  // (loading the driver, some 50 ms on llvmpipe), which needs no glslang. A fresh `grader check`
  // and each worker of `grade` wait for the longer of the two, not for both.
  Result<std::array<std::string, 2>> reference = read_reference(session->task_);
  std::future<frontend::Analysis> analysis;
  if (reference)
    analysis = std::async(std::launch::async, [&task = session->task_, &sources = *reference] {
      return frontend::analyze({task.vertex_file, sources[0]}, {task.fragment_file, sources[1]}, task.glsl);
    });
  StageTimer context_timer(&StageTimes::context);
  auto engine = engine::Engine::create(options.backend);
  context_timer.stop();
  StageTimer setup_timer(&StageTimes::setup);
  if (!engine)
    return fail("no rendering backend: " + std::string(engine::backend_name(options.backend)) + ": " +
                engine.error().message);
  session->engine_ = std::move(*engine);
  session->store_ = std::make_unique<RenderStore>(
      session->task_, *session->engine_, plan::setups(session->task_, size, size), size, options.cache_dir);
  session->store_->cache().trim(RenderCache::default_max_bytes());
  if (!reference) return std::unexpected(reference.error());
  if (auto built = session->build_reference(*reference, analysis.get()); !built) return std::unexpected(built.error());
  if (auto meshes = session->store_->load_meshes(); !meshes) return std::unexpected(meshes.error());
  if (auto prepared = session->prepare_reference_passes(); !prepared)
    return std::unexpected(prepared.error());
  return session;
}

// The task's [interface.uniforms] against the reference: every name a role the model needs is
// declared under must be a uniform the reference uses (else the name is misspelt, or the
// reference does not follow the declared model), and every declared uniform the reference has
// must have its role's type. Each error is at the declaration's line.
Result<void> Session::check_declared_names(const frontend::Analysis& reference) const {
  const std::vector<spec::NeededRole> needed = spec::needed_roles(task_);
  for (const spec::UniformBinding& b : task_.interface.uniforms) {
    const spec::RoleInfo& role = spec::role_info(b.role);
    const frontend::Variable* found = frontend::find_uniform(reference.uniforms, b.name);
    if (found != nullptr && !spec::role_accepts(b.role, found->type))
      return fail(b.where, "'" + b.name + "' is a " + found->type + " in the reference (" +
                               task_.reference_dir + "), but " + role.name + " is a " + role.type +
                               ": declare the " + role.type + " that carries it, or correct the reference");
    if (found != nullptr && found->type == "float" && role.type != std::string("float"))
      if (const Result<void> grey = spec::check_grey(task_, b.role); !grey)
        return fail(b.where, "'" + b.name + "' is a float in the reference (" + task_.reference_dir +
                                 "), one strength for every channel, but " + grey.error().message +
                                 ": give it one number (or a grey), or declare a vec3 in the reference");
    const bool is_needed = std::any_of(needed.begin(), needed.end(), [&](const spec::NeededRole& n) {
      return n.role == b.role && n.light == b.light;
    });
    if (found == nullptr && is_needed)
      return fail(b.where, "the reference (" + task_.reference_dir + ") uses no uniform '" + b.name +
                               "', which " + role.name +
                               " is declared as here and the task needs: the name is misspelt, or the "
                               "reference computes it otherwise");
    // A directional light placed by its light_position alone needs the vec4 that carries w = 0.
    const bool directional_slot = std::any_of(task_.lights.begin(), task_.lights.end(), [&](const spec::LightSetup& l) {
      return b.light < static_cast<int>(l.lights.size()) &&
             l.lights[static_cast<std::size_t>(b.light)].kind == spec::LightKind::directional;
    });
    if (b.role == spec::Role::light_position && found != nullptr && found->type != "vec4" && directional_slot &&
        task_.interface.find(spec::Role::light_direction, b.light) == nullptr &&
        (task_.judged(spec::Term::diffuse) || task_.judged(spec::Term::specular)))
      return fail(b.where, "'" + b.name + "' is a vec3 in the reference (" + task_.reference_dir +
                               "), which cannot carry a directional light, and no light_direction is "
                               "declared for that light: declare light_direction, or a vec4 light position "
                               "(w = 0 for a directional light)");
  }
  return {};
}

// The reference solution: it must compile and link, or the task is broken.
Result<void> Session::build_reference(const std::array<std::string, 2>& sources, const frontend::Analysis& analysis) {
  if (analysis.linked)
    if (Result<void> declared = check_declared_names(analysis); !declared) return declared;
  const frontend::InterfaceCheck interface = frontend::check_interface(analysis, task_);
  const engine::ProgramBuild build =
      engine_->build_program(program_source(task_, sources[0], sources[1], interface.color_output));
  if (build.linked && analysis.linked && interface.drivable) {
    store_->set_reference(build.id, sources[0] + '\0' + sources[1]);
    return {};
  }
  // What went wrong first, in the task author's terms: glslang's errors when it refused the
  // reference (then the interface check and the driver only repeat it), else the interface's,
  // else the driver's log.
  std::string log;
  for (const Diagnostic& d : analysis.diagnostics) log += format_location(d.where) + ": " + d.message + "\n";
  if (analysis.linked)
    for (const Finding& f : interface.findings)
      if (f.severity == Severity::error) log += f.message + "\n";
  if (log.empty()) log = build.vertex_log + build.fragment_log + build.link_log;
  return fail("task '" + task_.name + "': the reference solution in " + task_.reference_dir +
              " does not build:\n" + log);
}

// What every check needs of the reference, made before the session counts as open, so that a
// time limit counted from then is the submission's own time: each standard pass of the reference
// with its sensitivity renders (drawn, or read from the render cache). A check does all of it
// anyway. (glslang's first parse in the process, some 65 ms, was the reference's.)
Result<void> Session::prepare_reference_passes() {
  const std::vector<plan::Setup>& setups = store_->setups();
  for (std::size_t s = 0; s < setups.size(); ++s)
    for (const plan::Pass& pass : plan::standard_passes(task_)) store_->prepare(s, pass);
  // A scene whose object the reference puts nowhere on screen (outside the camera's view,
  // behind it, too small for a pixel) cannot tell a right answer from a wrong one: every
  // submission that draws nothing there would agree with it. The task is broken at that scene.
  for (std::size_t s = 0; s < setups.size(); ++s) {
    const Image& full = store_->reference_render(s, plan::full_pass());
    if (full.any_covered()) continue;
    const spec::Scene& scene = task_.scenes[setups[s].scene];
    return fail(
        scene.where,
        "the reference draws nothing of scene '" + scene.name + "' under light '" +
            task_.lights[setups[s].light].name +
            "': the object is outside the camera's view or too small to cover a pixel (look at camera.eye, "
            "camera.target, model.translate and model.scale), so no submission could be judged there");
  }
  return {};
}

Report Session::check(const Submission& submission, const std::string& out_dir) {
  if (out_dir.empty()) return run_steps(submission, nullptr, std::nullopt);
  report::FolderFiles folder(out_dir);
  return run_steps(submission, &folder, std::nullopt);
}

Report Session::check(const Submission& submission, report::RenderSink& images) {
  return run_steps(submission, &images, std::nullopt);
}

Session::Page Session::check_page(const Submission& submission) {
  report::MemoryFiles images;
  Page page;
  page.report = check(submission, images);
  page.html = report::submission_html(page.report, images);
  return page;
}

Report Session::check_scaled(const Submission& submission, const plan::TermScale& scale) {
  return run_steps(submission, nullptr, scale);
}

Report Session::run_steps(const Submission& submission, report::RenderSink* images,
                          const std::optional<plan::TermScale>& scale) {
  // This session's context, which another session in the same process may have replaced.
  engine_->make_current();
  store_->reset_count();
  Grading g;
  g.submission = submission;
  g.images = images;
  g.scale = scale;
  using Step = bool (Session::*)(Grading&);
  static constexpr Step kSteps[] = {
      &Session::read_files,       &Session::compile,  &Session::check_interface, &Session::build,
      &Session::render_and_judge, &Session::diagnose, &Session::write_images};
  for (Step step : kSteps)
    if (!(this->*step)(g)) break;
  store_->give_back(g.renders);
  if (g.program >= 0) engine_->release_program(g.program);
  return report_of(g);
}

// Both files, read safely (session/submission_files.h); a file that cannot be read is a
// compile_error with a diagnostic that says why.
bool Session::read_files(Grading& g) {
  const Submission& s = g.submission;
  bool files_ok = true;
  const std::vector<std::string>* task_names[2] = {&task_.vertex_names, &task_.fragment_names};
  bool missing = false;
  for (int i = 0; i < 2; ++i) {
    const char* stage = i == 0 ? "vertex" : "fragment";
    // In a folder: one of the task's file names, in it or below it (then named by its path there).
    std::expected<FolderFile, FileProblem> file;
    if (s.files) {
      // In memory (an upload): named as it came, its text checked as a file's is.
      const InMemoryFile& given = (*s.files)[static_cast<std::size_t>(i)];
      const std::string name = upload_name(given.name, (*task_names[i]).front());
      g.names[i] = name;  // the report names it as it came, even when its text is refused
      auto text = check_shader_text(given.text, name, stage);
      file = text ? std::expected<FolderFile, FileProblem>(FolderFile{name, std::move(*text)})
                  : std::unexpected(FileProblem{text.error(), false});
    } else if (s.folder.empty()) {
      const std::string& path = i == 0 ? s.vertex_path : s.fragment_path;
      const std::string name = fs::path(path).filename().string();
      auto text = read_shader_file(path, name, stage, "");
      std::error_code ec;
      file = text ? std::expected<FolderFile, FileProblem>(FolderFile{name, std::move(*text)})
                  : std::unexpected(FileProblem{text.error(), !fs::exists(fs::symlink_status(path, ec))});
    } else {
      file = read_folder_file(s.folder, *task_names[i], stage);
    }
    if (file) {
      g.names[i] = file->name;
      g.sources[i] = file->text;
      g.files.push_back({file->name, file->text});
    } else {
      files_ok = false;
      missing = missing || file.error().missing;
      g.diagnostics.push_back(file.error().diagnostic);
    }
  }
  // A file that is not there at all is its own verdict; one there but unreadable (too large,
  // not text, a link out of the folder) is a compile_error.
  if (!files_ok) g.verdict = missing ? Verdict::missing_file : Verdict::compile_error;
  return files_ok;
}

// glslang, both stages and the link. When it refuses a stage that the GL driver would take,
// a diagnostic says so: the student's own machine may accept it, and the difference is worth
// knowing. The driver's columns are taken where glslang gives none.
bool Session::compile(Grading& g) {
  StageTimer frontend_timer(&StageTimes::frontend);
  frontend::Analysis analysis = frontend::analyze({g.names[0], g.sources[0]}, {g.names[1], g.sources[1]}, task_.glsl);
  g.diagnostics.insert(g.diagnostics.end(), analysis.diagnostics.begin(), analysis.diagnostics.end());
  frontend_timer.stop();
  if (analysis.vertex_compiled && analysis.fragment_compiled) {
    if (!analysis.linked) g.verdict = Verdict::link_error;
    g.analysis = std::move(analysis);
    return analysis.linked;
  }
  const engine::ProgramBuild driver =
      engine_->build_program(program_source(task_, frontend::without_line_directives(g.sources[0]),
                                            frontend::without_line_directives(g.sources[1])));
  if (driver.linked) engine_->release_program(driver.id);
  const frontend::ShaderFile files[2] = {{g.names[0], g.sources[0]}, {g.names[1], g.sources[1]}};
  frontend::take_driver_columns(g.diagnostics, driver_diagnostics(driver, g.names[0], g.names[1]), &files[0],
                                &files[1]);
  const std::pair<bool, bool> stages[2] = {{analysis.vertex_compiled, driver.vertex_compiled},
                                           {analysis.fragment_compiled, driver.fragment_compiled}};
  for (int i = 0; i < 2; ++i) {
    if (stages[i].first || !stages[i].second) continue;
    Diagnostic d;
    d.stage = i == 0 ? "vertex" : "fragment";
    // A file refused for its #version is refused by the course's rule, not by GLSL.
    if (std::any_of(g.diagnostics.begin(), g.diagnostics.end(),
                    [&](const Diagnostic& e) { return e.stage == d.stage && e.source == "grader"; }))
      continue;
    d.where.file = g.names[i];
    d.severity = Severity::info;
    d.source = "driver";
    d.message = "this GL driver (" + renderer() +
                ") accepts this file, but GLSL 3.30 core does not: "
                "other drivers will refuse it too";
    g.diagnostics.push_back(d);
  }
  g.verdict = Verdict::compile_error;
  return false;
}

// The interface against the task (frontend/interface.h), from glslang's reflection: its findings
// go into the report; a submission the grader cannot drive (no colour output, a missing
// attribute) stops here.
bool Session::check_interface(Grading& g) {
  StageTimer interface_timer(&StageTimes::frontend);
  const frontend::InterfaceCheck interface = frontend::check_interface(g.analysis, task_);
  g.findings.insert(g.findings.end(), interface.findings.begin(), interface.findings.end());
  g.unset = interface.unset;
  if (!interface.drivable) {
    g.verdict = Verdict::interface_error;
    return false;
  }
  g.color_output = interface.color_output;
  return true;
}

// The GL driver's compile and link, which may disagree with glslang. The compilers see the files
// without their `#line` directives, so that every line a compiler names is the file's own.
bool Session::build(Grading& g) {
  StageTimer compile_timer(&StageTimes::compile);
  const engine::ProgramBuild build =
      engine_->build_program(program_source(task_, frontend::without_line_directives(g.sources[0]),
                                            frontend::without_line_directives(g.sources[1]), g.color_output));
  compile_timer.stop();
  if (build.linked) {
    g.program = build.id;
    return true;
  }
  for (Diagnostic& d : driver_diagnostics(build, g.names[0], g.names[1]))
    g.diagnostics.push_back(std::move(d));
  g.verdict = build.vertex_compiled && build.fragment_compiled ? Verdict::link_error : Verdict::compile_error;
  return false;
}

// Every standard pass of every setup, judged setup by setup (judge::judge_setup) beside the
// draws of the next; the pairs of terms a setup asks for are drawn and that setup judged again;
// then the verdicts combined.
bool Session::render_and_judge(Grading& g) {
  const std::vector<plan::Setup>& setups = store_->setups();
  const std::size_t terms = plan::lighting_terms(task_).size();
  g.renders.resize(setups.size());
  // Each setup is judged on a thread of its own as soon as its renders are drawn, while this
  // thread (the GL context's) draws the next setup's: judging is pure functions over the setup's
  // own renders (judge/), and nothing else touches them until its result is taken. A setup
  // whose terms share NaN is judged here at the end instead, once the blame over every setup
  // is known (docs/judging.md section 4); without such NaN the blame changes nothing. Without
  // CheckOptions::parallel_judging the same is done here, setup after setup.
  struct Judged {
    std::vector<std::uint8_t> shared;  // the setup's shared-NaN mask
    std::optional<judge::SetupJudgement> judgement;  // none when the blame is needed first
    double seconds = 0;
  };
  std::vector<Judged> judged;
  {
    std::optional<SerialJobs> judging;
    if (options_.parallel_judging) judging.emplace();
    std::vector<std::future<Judged>> pending;
    for (std::size_t s = 0; s < setups.size(); ++s) {
      g.renders[s].name = setups[s].name;
      for (const plan::Pass& pass : plan::standard_passes(task_))
        g.renders[s].passes.push_back(store_->render_submission(g.program, s, pass, g.scale));
      auto judge_alone = [this, &renders = g.renders[s], terms] {
        const auto start = std::chrono::steady_clock::now();
        Judged out;
        out.shared = judge::shared_nan_mask(task_, renders);
        if (std::find(out.shared.begin(), out.shared.end(), 1) == out.shared.end()) {
          const std::vector<bool> no_blame(terms, false);
          out.judgement = judge::judge_setup(task_, renders, &no_blame, &out.shared);
        }
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return out;
      };
      if (judging) {
        pending.push_back(judging->add(judge_alone));
      } else {
        judged.push_back(judge_alone());
        if (StageTimes* times = active_stage_times()) times->compare += judged.back().seconds;
      }
    }
    // What judging still takes once the last setup is drawn is what the check waits for.
    StageTimer wait_timer(&StageTimes::compare);
    for (std::future<Judged>& p : pending) {
      judged.push_back(p.get());
      if (StageTimes* times = active_stage_times()) times->compare_beside += judged.back().seconds;
    }
  }
  StageTimer nan_timer(&StageTimes::compare);
  // The NaN that several terms' renders share, per setup: its blame over all setups.
  std::vector<std::vector<std::uint8_t>> shared;
  for (Judged& j : judged) shared.push_back(std::move(j.shared));
  const std::vector<bool> nan_blame = judge::blame_shared_nan(task_, g.renders, &shared);
  nan_timer.stop();
  for (std::size_t s = 0; s < setups.size(); ++s) {
    StageTimer compare_timer(&StageTimes::compare);
    judge::SetupJudgement judgement = judged[s].judgement ? std::move(*judged[s].judgement)
                                                          : judge::judge_setup(task_, g.renders[s], &nan_blame, &shared[s]);
    compare_timer.stop();
    if (!judgement.pairs_wanted.empty()) {
      for (const plan::Pass& pass : judgement.pairs_wanted)
        g.renders[s].passes.push_back(store_->render_submission(g.program, s, pass, g.scale));
      StageTimer again_timer(&StageTimes::compare);
      judgement = judge::judge_setup(task_, g.renders[s], &nan_blame, &shared[s]);
    }
    g.setups.push_back(std::move(judgement));
  }
  StageTimer combine_timer(&StageTimes::compare);
  g.judgement = judge::combine(task_, g.setups);
  // A highlight whose exponent each student picks: fitted, when the task says so.
  fit_free_exponent(task_, *store_, g.renders, *g.judgement);
  g.findings.insert(g.findings.end(), g.judgement->findings.begin(), g.judgement->findings.end());
  g.verdict = g.judgement->passed ? Verdict::pass : Verdict::fail;
  return true;
}

namespace {

// A term that renders black while the shader reads a uniform the grader never sets: the
// finding names that uniform, the one a declared uniform of this term is one or two edits from
// (uAmbiantColor for uAmbientColor), else the only such uniform that stays zero. Returns the
// positions of the findings it named one in: that is their cause, not a library look-alike.
std::vector<std::size_t> name_unset_uniforms(const spec::Task& task, const std::vector<frontend::UnsetUniform>& unset,
                                             std::vector<Finding>& findings) {
  std::vector<std::size_t> named_at;
  const auto stays_zero = [](const frontend::UnsetUniform& u) { return u.zero; };
  const auto zero = std::count_if(unset.begin(), unset.end(), stays_zero);
  for (std::size_t at = 0; at < findings.size(); ++at) {
    Finding& f = findings[at];
    const auto* code = std::get_if<TermFaultCode>(&f.code);
    if (code == nullptr || code->fault != TermFault::missing || !f.term) continue;
    const frontend::UnsetUniform* named = nullptr;
    for (const frontend::UnsetUniform& u : unset) {
      const spec::UniformBinding* near = u.nearest.empty() ? nullptr : task.interface.find_name(u.nearest);
      if (near == nullptr || !u.zero) continue;
      const spec::RoleInfo& role = spec::role_info(near->role);
      const bool every_term = near->role == spec::Role::light_colour || near->role == spec::Role::object_colour;
      if (every_term || (role.term.has_value() && *role.term == *f.term)) named = &u;
    }
    if (named == nullptr && zero == 1) named = &*std::find_if(unset.begin(), unset.end(), stays_zero);
    if (named == nullptr) continue;
    f.message += " Your shader reads '" + named->name + "', which this task does not declare, so it stays zero" +
                 (named->nearest.empty() ? "." : ": did you mean '" + named->nearest + "'?");
    named_at.push_back(at);
  }
  return named_at;
}

}  // namespace

// The library mistake that explains each wrong term, if one does (judge/diagnose.h).
bool Session::diagnose(Grading& g) {
  // A term dark because it reads a uniform the grader never sets is explained by that; the
  // library explains the others.
  const std::vector<std::size_t> named = name_unset_uniforms(task_, g.unset, g.findings);
  if (task_.mistakes.empty()) return true;
  std::vector<std::pair<std::size_t, Finding>> kept;
  for (auto at = named.rbegin(); at != named.rend(); ++at) {
    kept.emplace_back(*at, std::move(g.findings[*at]));
    g.findings.erase(g.findings.begin() + static_cast<std::ptrdiff_t>(*at));
  }
  std::set<spec::Term> wrong_terms;
  for (const judge::TermVerdict& v : g.judgement->terms)
    if (v.status == TermStatus::wrong) wrong_terms.insert(v.term);
  store_->set_submission_program(g.program);
  judge::explain_findings(task_, g.renders, wrong_terms, *store_, g.findings);
  store_->set_submission_program(-1);
  for (auto it = kept.rbegin(); it != kept.rend(); ++it)
    g.findings.insert(g.findings.begin() + static_cast<std::ptrdiff_t>(it->first), std::move(it->second));
  return true;
}

// The pictures, when there is somewhere to put them (an output folder, memory); a folder that
// cannot be written is a warning in the report, not a failed grading.
bool Session::write_images(Grading& g) {
  if (g.images == nullptr) return true;
  report::ImageOptions images;
  if (options_.images == CheckOptions::Images::shown)
    images = shown_images(*g.judgement, g.findings, g.setups);
  images.exr = options_.exr;
  images.readout = report::readout_passes(g.findings);
  if (auto written = report::write_renders(*g.images, task_, g.renders, g.setups, images); !written) {
    Finding f;
    f.severity = Severity::warning;
    f.code = Rule::output_images;
    f.message = "The images could not be written: " + format_problem(written.error());
    g.findings.push_back(f);
  } else {
    g.imaged_setups = std::move(written->setups);
    g.imaged_passes = std::move(written->passes);
  }
  return true;
}

// The report, from what the steps found.
Report Session::report_of(Grading& g) const {
  const Submission& s = g.submission;
  Report report = untested_report(task_, s.folder.empty() ? s.vertex_path + " " + s.fragment_path : s.folder);
  if (s.folder.empty()) report.submission_files = {s.vertex_path, s.fragment_path};
  if (s.files) {
    // Uploaded: the report names the files as they came (read_files names both, refused or not;
    // the reproduce command is then the one a student runs on the files they have).
    report.submission_files = {g.names[0], g.names[1]};
    report.submission = g.names[0] + " " + g.names[1];
  }
  report.task_digest = task_digest_;
  report.renderer = renderer();
  report.resolution = store_->resolution();
  report.verdict = g.verdict;
  report.diagnostics = std::move(g.diagnostics);
  report.sources = std::move(g.files);
  report.imaged_setups = std::move(g.imaged_setups);
  report.imaged_passes = std::move(g.imaged_passes);
  if (g.judgement) {
    const judge::Judgement& judgement = *g.judgement;
    for (std::size_t i = 0; i < g.setups.size(); ++i) {
      const judge::SetupJudgement& setup = g.setups[i];
      SceneReport scene{setup.name, {}, spec::describe_setup(task_, setup.name), store_->setups()[i].width};
      for (const judge::TermCheck& check : setup.terms) {
        // A term the whole judgement clears (wrong only together with a term wrong alone
        // elsewhere) is not listed as wrong in any scene either.
        const bool cleared = std::any_of(judgement.terms.begin(), judgement.terms.end(), [&](const auto& v) {
          return v.term == check.term && v.status != TermStatus::wrong;
        });
        if (check.status == TermStatus::wrong && !cleared) scene.wrong.push_back(check.term);
      }
      report.scenes.push_back(std::move(scene));
    }
    report.terms.clear();
    for (const judge::TermVerdict& v : judgement.terms) {
      TermReport term;
      term.term = v.term;
      term.status = v.status;
      term.weight = task_.judged(v.term)->weight;
      term.setups_judged = v.setups_judged;
      term.setups_wrong = v.setups_wrong;
      term.worst_scene = v.worst_setup;
      term.fail_fraction = v.fail_fraction;
      term.worst_excess = v.worst_excess;
      term.non_finite = v.non_finite;
      term.tolerance = v.tolerance.absolute;
      term.max_fail_fraction = v.tolerance.max_fail_fraction;
      term.fault = v.how;
      term.setups = v.setups;
      report.terms.push_back(term);
    }
  }
  report.findings = std::move(g.findings);
  if (g.judgement) report.score = report::score_of(report);
  report.renders = store_->renders();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - g.start).count();
  return report;
}

}  // namespace grader::runner
