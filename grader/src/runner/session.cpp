#include "runner/session.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

#include "core/score.h"
#include "core/stage_times.h"
#include "frontend/frontend.h"
#include "frontend/interface.h"
#include "judge/judge.h"
#include "report/images.h"
#include "report/json.h"
#include "runner/render_cache.h"
#include "runner/submission_files.h"
#include "runner/unfinished.h"
#include "scene/mesh.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

// glibc hands llvmpipe's per-draw memory back after every draw and faults it in again;
// keeping it makes draws ~3x faster (docs/platform.md section 5).
void tune_malloc() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
  });
}

std::string mesh_key(const spec::MeshSpec& m) {
  return m.shape + ":" + std::to_string(m.slices) + "x" + std::to_string(m.stacks) + ":" +
         std::to_string(m.divisions) + ":" + std::to_string(m.major) + "," + std::to_string(m.minor) + ":" +
         std::to_string(m.rings) + "x" + std::to_string(m.sides) + ":" + m.file;
}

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

}  // namespace

std::expected<std::unique_ptr<Session>, GraderError> Session::open(const spec::Task& task,
                                                                   const CheckOptions& options) {
  tune_malloc();
  std::unique_ptr<Session> session(new Session(task, options));
  session->width_ = session->height_ = options.resolution > 0 ? options.resolution : task.resolution;
  session->cache_.trim(RenderCache::default_max_bytes());

  StageTimer context_timer(&StageTimes::context);
  auto engine = engine::Engine::create(options.backend);
  context_timer.stop();
  StageTimer setup_timer(&StageTimes::setup);
  if (!engine)
    return std::unexpected(
        GraderError{"no rendering backend: " + std::string(engine::backend_name(options.backend)) + ": " +
                    engine.error()});
  session->engine_ = std::move(*engine);
  session->renderer_ = session->engine_->description();

  // The reference solution: it must compile and link, or the task is broken.
  std::string sources[2];
  const std::string names[2] = {task.vertex_file, task.fragment_file};
  for (int i = 0; i < 2; ++i) {
    auto text = read_shader_file((fs::path(task.reference_dir) / names[i]).string(), names[i],
                                 i == 0 ? "vertex" : "fragment", "");
    if (!text)
      return std::unexpected(GraderError{"task '" + task.name + "': reference " + text.error().message});
    sources[i] = *text;
  }
  const frontend::Analysis analysis = frontend::analyze({names[0], sources[0]}, {names[1], sources[1]});
  const frontend::InterfaceCheck interface = frontend::check_interface(analysis, task);
  const engine::ProgramBuild build =
      session->engine_->build_program({sources[0], sources[1], interface.color_output});
  if (!build.linked || !analysis.linked || !interface.drivable) {
    // What went wrong first, in the task author's terms: glslang's errors when it refused the
    // reference (then the interface check and the driver only repeat it), else the interface's,
    // else the driver's log.
    std::string log;
    for (const Diagnostic& d : analysis.diagnostics)
      log += format_location({d.file, d.line, d.column}) + ": " + d.message + "\n";
    if (analysis.linked)
      for (const Finding& f : interface.findings)
        if (f.severity == Severity::error) log += f.message + "\n";
    if (log.empty()) log = build.vertex_log + build.fragment_log + build.link_log;
    return std::unexpected(GraderError{"task '" + task.name + "': the reference solution in " +
                                       task.reference_dir + " does not build:\n" + log});
  }
  session->reference_program_ = build.id;
  session->reference_sources_ = sources[0] + '\0' + sources[1];

  // Meshes, once per distinct description.
  std::map<std::string, int> meshes;
  session->setups_ = plan::setups(task, session->width_, session->height_);
  for (const plan::Setup& setup : session->setups_) {
    const spec::MeshSpec& spec_mesh = task.scenes[setup.scene].mesh;
    const std::string key = mesh_key(spec_mesh);
    auto found = meshes.find(key);
    if (found == meshes.end()) {
      Result<scene::Mesh> mesh = scene::build_mesh(spec_mesh);
      if (!mesh) {
        Problem problem = mesh.error();
        return std::unexpected(GraderError{format_problem(problem) + " (mesh of scene '" +
                                           task.scenes[setup.scene].name + "' in " + task.spec_path + ")"});
      }
      found = meshes.emplace(key, session->engine_->upload_mesh(*mesh)).first;
      session->mesh_hash_[found->second] = CacheKey().add(*mesh).hex();
    }
    session->setup_mesh_.push_back(found->second);
  }
  // What every check needs of the reference, made now, before the session counts as open, so
  // that a time limit counted from then is the submission's own time: each standard pass of the
  // reference with its sensitivity renders (drawn, or read from the render cache). A check does
  // all of it anyway. (glslang's first parse in the process, some 65 ms, was the reference's.)
  session->kept_passes_.resize(session->setups_.size());
  for (std::size_t s = 0; s < session->setups_.size(); ++s)
    for (const plan::Pass& pass : plan::standard_passes(task))
      session->kept_passes_[s].try_emplace(
          pass.name, judge::PassRender{pass, session->reference_render(s, pass), Image(),
                                       session->sensitivity(s, pass)});

  // A scene whose object the reference puts nowhere on screen (outside the camera's view,
  // behind it, too small for a pixel) cannot tell a right answer from a wrong one: every
  // submission that draws nothing there would agree with it. The task is broken at that scene.
  for (std::size_t s = 0; s < session->setups_.size(); ++s) {
    const Image& full = session->reference_render(s, plan::full_pass());
    if (std::find(full.covered.begin(), full.covered.end(), std::uint8_t{1}) != full.covered.end()) continue;
    const spec::Scene& scene = task.scenes[session->setups_[s].scene];
    return std::unexpected(GraderError{
        format_location(scene.where) + ": the reference draws nothing of scene '" + scene.name +
        "' under light '" + task.lights[session->setups_[s].light].name +
        "': the object is outside the camera's view or too small to cover a pixel (look at camera.eye, "
        "camera.target, model.translate and model.scale), so no submission could be judged there"});
  }
  return session;
}

CacheKey Session::render_key(const std::string& sources, std::size_t setup, const UniformSet& uniforms,
                             const char* what) const {
  CacheKey key;
  key.add(std::string("grader render cache ") + std::to_string(kRenderCacheVersion)).add(what);
  key.add(renderer_).add(sources).add(mesh_hash_.at(setup_mesh_[setup])).add(uniforms);
  key.add(static_cast<std::int64_t>(width_)).add(static_cast<std::int64_t>(height_));
  return key;
}

Image Session::render_ours(int program, const std::string& sources, std::size_t setup,
                           const UniformSet& uniforms) {
  const CacheKey key = render_key(sources, setup, uniforms, "image");
  StageTimer load_timer(&StageTimes::cache);
  if (std::optional<Image> cached = cache_.load_image(key); cached && cached->width == width_) return *cached;
  load_timer.stop();
  ++renders_;
  Image image = engine_->render(program, setup_mesh_[setup], uniforms, width_, height_);
  StageTimer store_timer(&StageTimes::cache);
  cache_.store_image(key, image);
  return image;
}

const Image& Session::reference_render(std::size_t setup, const plan::Pass& pass) {
  const auto key = std::make_pair(setup, pass.name);
  auto found = reference_cache_.find(key);
  if (found != reference_cache_.end()) return found->second;
  Image image =
      render_ours(reference_program_, reference_sources_, setup, plan::pass_uniforms(setups_[setup], pass));
  return reference_cache_.emplace(key, std::move(image)).first->second;
}

const std::vector<float>& Session::sensitivity(std::size_t setup, const plan::Pass& pass) {
  const auto key = std::make_pair(setup, pass.name);
  if (auto found = sensitivity_cache_.find(key); found != sensitivity_cache_.end()) return found->second;
  std::vector<float> result;
  if (pass.kind == plan::PassKind::isolated) {
    const spec::JudgedTerm* judged = task_.judged(pass.terms.front());
    const float degrees =
        judged ? judged->tolerance.sensitivity_degrees : task_.tolerance.sensitivity_degrees;
    const UniformSet uniforms = plan::pass_uniforms(setups_[setup], pass);
    CacheKey cache_key = render_key(reference_sources_, setup, uniforms, "sensitivity");
    cache_key.add(&degrees, sizeof degrees);
    StageTimer load_timer(&StageTimes::cache);
    std::optional<std::vector<float>> cached = cache_.load_floats(cache_key);
    load_timer.stop();
    if (cached && cached->size() == static_cast<std::size_t>(width_) * height_) {
      result = std::move(*cached);
    } else {
      std::vector<Image> perturbed;
      for (const UniformSet& changed : plan::perturbations(setups_[setup], uniforms, degrees)) {
        ++renders_;
        perturbed.push_back(
            engine_->render(reference_program_, setup_mesh_[setup], changed, width_, height_));
      }
      if (!perturbed.empty()) result = judge::sensitivity_image(reference_render(setup, pass), perturbed);
      StageTimer store_timer(&StageTimes::cache);
      cache_.store_floats(cache_key, result);
    }
  } else if (pass.kind != plan::PassKind::dark) {
    // A sum of terms is as sensitive as its terms together.
    for (spec::Term term : plan::lighting_terms(task_)) {
      if (std::find(pass.terms.begin(), pass.terms.end(), term) == pass.terms.end()) continue;
      const std::vector<float>& part = sensitivity(setup, plan::isolated_pass(term));
      if (part.empty()) continue;
      if (result.empty()) result.assign(part.size(), 0.0f);
      for (std::size_t i = 0; i < part.size(); ++i) result[i] += part[i];
    }
  }
  return sensitivity_cache_.emplace(key, std::move(result)).first->second;
}

const Image* Session::mistake_render(std::size_t mistake, std::size_t setup, const plan::Pass& pass) {
  auto program = mistake_programs_.find(mistake);
  if (program == mistake_programs_.end()) {
    // The sources are read now; the program is built only when a render is not on disk.
    const spec::Mistake& m = task_.mistakes[mistake];
    auto vertex =
        read_shader_file((fs::path(m.folder) / task_.vertex_file).string(), task_.vertex_file, "vertex", "");
    auto fragment = read_shader_file((fs::path(m.folder) / task_.fragment_file).string(), task_.fragment_file,
                                     "fragment", "");
    MistakeProgram entry;
    if (vertex && fragment) {
      entry.sources = *vertex + '\0' + *fragment;
      entry.readable = true;
    }
    program = mistake_programs_.emplace(mistake, std::move(entry)).first;
  }
  MistakeProgram& entry = program->second;
  if (!entry.readable) return nullptr;
  const auto key = std::make_tuple(mistake, setup, pass.name);
  auto found = mistake_cache_.find(key);
  if (found != mistake_cache_.end()) {
    // Used last, dropped last: the renders diagnose() holds at once are always the newest.
    mistake_order_.splice(mistake_order_.end(), mistake_order_, found->second.second);
    return &found->second.first;
  }
  const UniformSet uniforms = plan::pass_uniforms(setups_[setup], pass);
  const CacheKey cache_key = render_key(entry.sources, setup, uniforms, "image");
  StageTimer load_timer(&StageTimes::cache);
  std::optional<Image> image = cache_.load_image(cache_key);
  load_timer.stop();
  if (!image || image->width != width_) {
    if (entry.id < 0 && !entry.build_failed) {
      const std::size_t split = entry.sources.find('\0');
      const engine::ProgramBuild build =
          engine_->build_program({entry.sources.substr(0, split), entry.sources.substr(split + 1), ""});
      entry.id = build.id;
      entry.build_failed = !build.linked;
    }
    if (entry.build_failed) return nullptr;
    ++renders_;
    image = engine_->render(entry.id, setup_mesh_[setup], uniforms, width_, height_);
    StageTimer store_timer(&StageTimes::cache);
    cache_.store_image(cache_key, *image);
  }
  // 64 MiB of mistake renders (about 240 at 128 px), and never fewer than four per setup:
  // diagnose() holds one mistake's full renders of every setup at once.
  const std::size_t image_bytes = image->rgba.size() * sizeof(float) + image->covered.size();
  const std::size_t kept =
      std::max<std::size_t>((64u << 20) / std::max<std::size_t>(image_bytes, 1), 4 * setups_.size() + 4);
  while (mistake_cache_.size() >= kept && !mistake_order_.empty()) {
    mistake_cache_.erase(mistake_order_.front());
    mistake_order_.pop_front();
  }
  mistake_order_.push_back(key);
  return &mistake_cache_.emplace(key, std::pair{std::move(*image), std::prev(mistake_order_.end())})
              .first->second.first;
}

// For each wrong term, the library mistake whose renders agree with the submission's in every
// setup, if there is one; the term's finding then names it. Nothing is claimed otherwise. A
// mistake must agree on the render of every term it makes wrong, not only the finding's: a
// mistake that borrows another term's uniform renders nothing alone, like many others do, and
// only its other terms tell it apart (ambient from uKd is not the swapped light intensities).
void Session::diagnose(Report& report, const std::vector<judge::SetupRenders>& renders) {
  std::set<spec::Term> wrong_terms;
  for (const TermReport& term : report.terms)
    if (term.status == TermStatus::wrong) wrong_terms.insert(*spec::parse_term(term.name));
  struct Candidate {
    std::size_t mistake;
    double agreement;  // the worst over the renders of every term it makes wrong
    double picture;    // on the full picture, to break ties
    bool same_terms;   // makes exactly the terms wrong that the submission has wrong
    auto key() const { return std::make_tuple(same_terms, agreement, picture); }
  };
  std::map<std::size_t, std::optional<Candidate>> judged;  // each mistake is judged once
  const plan::Pass full = plan::full_pass();
  auto judge_mistake = [&](std::size_t m, spec::Term first) -> std::optional<Candidate> {
    const spec::Mistake& mistake = task_.mistakes[m];
    double agreement = 1.0;
    // Term by term and setup by setup, so that a mistake that disagrees early costs no more
    // renders, loads or memory; the finding's own term first, where most candidates fail.
    std::vector<spec::Term> order{first};
    for (spec::Term term : mistake.terms)
      if (term != first) order.push_back(term);
    for (spec::Term term : order) {
      const plan::Pass pass = term == spec::Term::geometry ? full : plan::isolated_pass(term);
      for (std::size_t s = 0; s < setups_.size(); ++s) {
        const judge::PassRender* submission = renders[s].find(pass.name);
        const Image* expected = submission ? mistake_render(m, s, pass) : nullptr;
        if (!expected) return std::nullopt;
        StageTimer diagnose_timer(&StageTimes::diagnose);
        const std::optional<double> here =
            judge::mistake_agreement(task_, term, {{&submission->submission, expected}});
        if (!here) return std::nullopt;
        agreement = std::min(agreement, *here);
      }
    }
    std::vector<std::pair<const Image*, const Image*>> pictures;
    for (std::size_t s = 0; s < setups_.size(); ++s) {
      const judge::PassRender* submission_full = renders[s].find(full.name);
      const Image* expected_full = submission_full ? mistake_render(m, s, full) : nullptr;
      if (!expected_full) return std::nullopt;
      pictures.emplace_back(&submission_full->submission, expected_full);
    }
    if (setups_.empty() || mistake.terms.empty()) return std::nullopt;
    StageTimer diagnose_timer(&StageTimes::diagnose);
    const std::set<spec::Term> terms(mistake.terms.begin(), mistake.terms.end());
    return Candidate{m, agreement, judge::picture_agreement(task_, pictures), terms == wrong_terms};
  };
  for (Finding& finding : report.findings) {
    if (finding.severity != Severity::error || finding.term.empty()) continue;
    const std::optional<spec::Term> term = spec::parse_term(finding.term);
    if (!term || finding.code.rfind(finding.term + ".", 0) != 0) continue;
    std::optional<Candidate> best;
    for (std::size_t m = 0; m < task_.mistakes.size(); ++m) {
      const spec::Mistake& mistake = task_.mistakes[m];
      if (std::find(mistake.terms.begin(), mistake.terms.end(), *term) == mistake.terms.end()) continue;
      // A mistake that would make a term wrong that the submission has right cannot be it.
      const bool within = std::all_of(mistake.terms.begin(), mistake.terms.end(),
                                      [&](spec::Term t) { return wrong_terms.contains(t); });
      if (!within) continue;
      auto found = judged.find(m);
      if (found == judged.end()) found = judged.emplace(m, judge_mistake(m, *term)).first;
      const std::optional<Candidate>& candidate = found->second;
      if (candidate && (!best || candidate->key() > best->key())) best = candidate;
    }
    if (best) judge::explain_with_mistake(finding, task_.mistakes[best->mistake], best->agreement);
  }
}

Report Session::check(const Submission& submission, const std::string& out_dir) {
  const auto start = std::chrono::steady_clock::now();
  renders_ = 0;
  Report report = untested_report(task_, submission.folder.empty()
                                             ? submission.vertex_path + " " + submission.fragment_path
                                             : submission.folder);
  report.renderer = renderer_;
  report.resolution = width_;
  auto finish = [&](Report r) {
    r.renders = renders_;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };

  // Read the two files.
  std::string sources[2];
  const std::string names[2] = {task_.vertex_file, task_.fragment_file};
  bool files_ok = true;
  for (int i = 0; i < 2; ++i) {
    const std::string path = submission.folder.empty()
                                 ? (i == 0 ? submission.vertex_path : submission.fragment_path)
                                 : (fs::path(submission.folder) / names[i]).string();
    const std::string shown = submission.folder.empty() ? fs::path(path).filename().string() : names[i];
    auto text = read_shader_file(path, shown, i == 0 ? "vertex" : "fragment", submission.folder);
    if (text) {
      sources[i] = *text;
      report.sources.push_back({shown, *text});
    } else {
      files_ok = false;
      report.diagnostics.push_back(text.error());
    }
  }
  const std::string vertex_name =
      submission.folder.empty() ? fs::path(submission.vertex_path).filename().string() : names[0];
  const std::string fragment_name =
      submission.folder.empty() ? fs::path(submission.fragment_path).filename().string() : names[1];
  if (!files_ok) {
    report.verdict = Verdict::compile_error;
    return finish(report);
  }

  // What the compilers see: the files without their `#line` directives, so that every line a
  // compiler names is the file's own (frontend::without_line_directives).
  const std::string compiled[2] = {frontend::without_line_directives(sources[0]),
                                   frontend::without_line_directives(sources[1])};

  // The front end: glslang first, then the interface.
  StageTimer frontend_timer(&StageTimes::frontend);
  const frontend::Analysis analysis =
      frontend::analyze({vertex_name, sources[0]}, {fragment_name, sources[1]});
  report.diagnostics.insert(report.diagnostics.end(), analysis.diagnostics.begin(),
                            analysis.diagnostics.end());
  frontend_timer.stop();
  if (!analysis.vertex_compiled || !analysis.fragment_compiled) {
    // Say so when the GL driver would have taken a stage that glslang refuses: the student's
    // own machine may accept it, and the difference is worth knowing.
    const engine::ProgramBuild driver = engine_->build_program({compiled[0], compiled[1], ""});
    if (driver.linked) engine_->release_program(driver.id);
    const frontend::ShaderFile files[2] = {{vertex_name, sources[0]}, {fragment_name, sources[1]}};
    frontend::take_driver_columns(report.diagnostics, driver_diagnostics(driver, vertex_name, fragment_name),
                                  &files[0], &files[1]);
    const std::pair<bool, bool> stages[2] = {{analysis.vertex_compiled, driver.vertex_compiled},
                                             {analysis.fragment_compiled, driver.fragment_compiled}};
    for (int i = 0; i < 2; ++i) {
      if (stages[i].first || !stages[i].second) continue;
      Diagnostic d;
      d.stage = i == 0 ? "vertex" : "fragment";
      // A file refused for its #version is refused by the course's rule, not by GLSL.
      if (std::any_of(report.diagnostics.begin(), report.diagnostics.end(),
                      [&](const Diagnostic& e) { return e.stage == d.stage && e.source == "grader"; }))
        continue;
      d.file = i == 0 ? vertex_name : fragment_name;
      d.severity = Severity::info;
      d.source = "driver";
      d.message = "this GL driver (" + renderer_ +
                  ") accepts this file, but GLSL 3.30 core does not: "
                  "other drivers will refuse it too";
      report.diagnostics.push_back(d);
    }
    report.verdict = Verdict::compile_error;
    return finish(report);
  }
  if (!analysis.linked) {
    report.verdict = Verdict::link_error;
    return finish(report);
  }
  StageTimer interface_timer(&StageTimes::frontend);
  const frontend::InterfaceCheck interface = frontend::check_interface(analysis, task_);
  interface_timer.stop();
  report.findings.insert(report.findings.end(), interface.findings.begin(), interface.findings.end());
  if (!interface.drivable) {
    report.verdict = Verdict::interface_error;
    return finish(report);
  }

  // The driver, which may disagree with glslang.
  StageTimer compile_timer(&StageTimes::compile);
  const engine::ProgramBuild build =
      engine_->build_program({compiled[0], compiled[1], interface.color_output});
  compile_timer.stop();
  if (!build.linked) {
    for (Diagnostic& d : driver_diagnostics(build, vertex_name, fragment_name))
      report.diagnostics.push_back(std::move(d));
    report.verdict =
        build.vertex_compiled && build.fragment_compiled ? Verdict::link_error : Verdict::compile_error;
    return finish(report);
  }
  report = grade_program(std::move(report), build.id, out_dir);
  engine_->release_program(build.id);
  return finish(report);
}

namespace {

// The images the HTML report shows (report/html.h): the whole picture and each wrong term
// alone, where each wrong term shows most and in the scenes the findings name; the whole
// picture of the first setup when nothing is wrong, so there is a picture to compare.
report::ImageOptions shown_images(const Report& report) {
  report::ImageOptions out;
  auto add = [](std::vector<std::string>& list, const std::string& item) {
    if (!item.empty() && std::find(list.begin(), list.end(), item) == list.end()) list.push_back(item);
  };
  add(out.passes, "full");
  for (const TermReport& term : report.terms)
    if (term.status == TermStatus::wrong) {
      add(out.setups, term.worst_scene);
      add(out.passes, term.name);
    }
  for (const Finding& finding : report.findings)
    if (finding.severity == Severity::error) {
      add(out.setups, finding.scene);
      add(out.passes, finding.term);
    }
  if (out.setups.empty() && !report.scenes.empty()) add(out.setups, report.scenes.front().name);
  return out;
}

}  // namespace

Report Session::grade_program(Report report, int program, const std::string& out_dir) {
  std::vector<judge::SetupRenders> all_renders(setups_.size());
  kept_passes_.resize(setups_.size());
  // A pass is lent from kept_passes_ for this submission and given back at the end, so what the
  // judge derives from the reference alone (judge::PassRender) is made once per session.
  auto render_pass = [&](std::size_t s, const plan::Pass& pass) {
    ++renders_;
    Image submission =
        engine_->render(program, setup_mesh_[s], plan::pass_uniforms(setups_[s], pass), width_, height_);
    auto kept = kept_passes_[s].find(pass.name);
    if (kept == kept_passes_[s].end())
      kept = kept_passes_[s]
                 .emplace(pass.name,
                          judge::PassRender{pass, reference_render(s, pass), Image(), sensitivity(s, pass)})
                 .first;
    all_renders[s].passes.push_back(std::move(kept->second));
    kept_passes_[s].erase(kept);
    all_renders[s].passes.back().submission = std::move(submission);
  };
  struct GiveBack {
    std::vector<judge::SetupRenders>& renders;
    std::vector<std::map<std::string, judge::PassRender>>& kept;
    ~GiveBack() {
      for (std::size_t s = 0; s < renders.size(); ++s)
        for (judge::PassRender& pass : renders[s].passes) {
          pass.submission = Image();
          const std::string name = pass.pass.name;
          kept[s].insert_or_assign(name, std::move(pass));
        }
    }
  } give_back{all_renders, kept_passes_};
  for (std::size_t s = 0; s < setups_.size(); ++s) {
    all_renders[s].label = setups_[s].label;
    for (const plan::Pass& pass : plan::standard_passes(task_)) render_pass(s, pass);
  }
  StageTimer nan_timer(&StageTimes::compare);
  const std::vector<bool> nan_blame = judge::blame_shared_nan(task_, all_renders);
  nan_timer.stop();
  std::vector<judge::SetupJudgement> judgements;
  for (std::size_t s = 0; s < setups_.size(); ++s) {
    StageTimer compare_timer(&StageTimes::compare);
    judge::SetupJudgement judgement = judge::judge_setup(task_, all_renders[s], &nan_blame);
    compare_timer.stop();
    if (!judgement.pairs_wanted.empty()) {
      for (const plan::Pass& pass : judgement.pairs_wanted) render_pass(s, pass);
      StageTimer again_timer(&StageTimes::compare);
      judgement = judge::judge_setup(task_, all_renders[s], &nan_blame);
    }
    judgements.push_back(std::move(judgement));
  }
  StageTimer combine_timer(&StageTimes::compare);
  const judge::Judgement judgement = judge::combine(task_, judgements);
  combine_timer.stop();
  for (const judge::SetupJudgement& setup : judgements) {
    SceneReport scene{setup.label, {}};
    for (const judge::TermCheck& check : setup.terms) {
      // A term the whole judgement clears (wrong only together with a term wrong alone
      // elsewhere) is not listed as wrong in any scene either.
      const bool cleared = std::any_of(judgement.terms.begin(), judgement.terms.end(), [&](const auto& v) {
        return v.term == check.term && v.status != judge::Status::wrong;
      });
      if (check.status == judge::Status::wrong && !cleared)
        scene.wrong.push_back(spec::term_name(check.term));
    }
    report.scenes.push_back(std::move(scene));
  }
  report.terms.clear();
  for (const judge::TermVerdict& v : judgement.terms) {
    TermReport term;
    term.name = spec::term_name(v.term);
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
    report.terms.push_back(term);
  }
  report.findings.insert(report.findings.end(), judgement.findings.begin(), judgement.findings.end());
  report.verdict = judgement.passed ? Verdict::pass : Verdict::fail;
  report.score = score_of(report);
  if (!task_.mistakes.empty()) diagnose(report, all_renders);
  if (!out_dir.empty()) {
    report::ImageOptions images;
    if (options_.images == CheckOptions::Images::shown) images = shown_images(report);
    images.exr = options_.exr;
    if (auto written = report::write_renders(out_dir, task_, all_renders, judgements, images); !written) {
      Finding f;
      f.severity = Severity::warning;
      f.code = "output.images";
      f.message = "The images could not be written: " + written.error();
      report.findings.push_back(f);
    } else {
      report.imaged_setups = std::move(*written);
    }
  }
  return report;
}

}  // namespace grader::runner
