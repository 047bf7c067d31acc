// A grading session: one task, one engine, the reference program and meshes built once and the
// reference renders kept (session/render_store.h), so that many submissions cost only their own
// renders. check() is an executor: it runs a submission through the steps of grading in order
// (read, compile, interface, build, render and judge, diagnose, images), each step a member
// function that says whether grading goes on, and builds the report once, at the end.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "frontend/frontend.h"
#include "grader/grader.h"
#include "plan/plan.h"
#include "session/render_store.h"

namespace grader::report {
class RenderSink;
}

namespace grader::runner {

class Session {
 public:
  static Result<std::unique_ptr<Session>> open(const spec::Task& task, const CheckOptions& options);
  // Its GL objects go with its own context current, whichever another session made current.
  ~Session() {
    if (engine_) engine_->make_current();
  }
  Report check(const Submission& submission) { return check(submission, options_.out_dir); }
  // The same, with the images (CheckOptions::images) written to `out_dir` (none when empty).
  Report check(const Submission& submission, const std::string& out_dir);
  // The same, with the same images put into `images` instead (report::MemoryFiles: kept in
  // memory, for `serve`); the report names them (imaged_setups, imaged_passes) as a folder's.
  Report check(const Submission& submission, report::RenderSink& images);
  // A report and its HTML page as one string with its pictures and pixels scripts inline
  // (report::submission_html with the files), the images kept in memory: with `files` set in
  // the submission, the grader reads none of it from disk and writes nothing. (Mesa keeps
  // compiled programs in its own disk cache unless MESA_SHADER_CACHE_DISABLE=true is set before
  // the session opens.) What `serve` answers.
  struct Page {
    Report report;
    std::string html;
  };
  Page check_page(const Submission& submission);
  // The submission with one lighting term scaled in every render it is judged on
  // (plan::pass_state): verify grades the reference so as the term-scaling mutants.
  Report check_scaled(const Submission& submission, const plan::TermScale& scale);
  const std::string& renderer() const { return store_->renderer(); }
  // session/task_digest.h: every file of the task, its reference and its meshes.
  const std::string& task_digest() const { return task_digest_; }
  const RenderCache& cache() const { return store_->cache(); }
  const std::vector<plan::Setup>& setups() const { return store_->setups(); }
  int resolution() const { return store_->resolution(); }
  const Image& reference_render(std::size_t setup, const plan::Pass& pass) {
    engine_->make_current();
    return store_->reference_render(setup, pass);
  }
  const std::vector<float>& sensitivity(std::size_t setup, const plan::Pass& pass) {
    engine_->make_current();
    return store_->sensitivity(setup, pass);
  }

 private:
  Session(const spec::Task& task, const CheckOptions& options) : task_(task), options_(options) {}
  // What open() does after the engine is made: each returns the reason the task is broken.
  // The reference's sources and glslang's analysis of them (made beside the GL context: open()).
  Result<void> build_reference(const std::array<std::string, 2>& sources, const frontend::Analysis& analysis);
  Result<void> check_declared_names(const frontend::Analysis& reference) const;
  Result<void> prepare_reference_passes();

  // One submission's way through check(): what each step found, for the next and the report.
  struct Grading;
  Report run_steps(const Submission& submission, report::RenderSink* images,
                   const std::optional<plan::TermScale>& scale);
  // The steps, in order. Each returns false when grading stops there (the verdict is set).
  bool read_files(Grading& g);
  bool compile(Grading& g);
  bool check_interface(Grading& g);
  bool build(Grading& g);
  bool render_and_judge(Grading& g);
  bool diagnose(Grading& g);
  bool write_images(Grading& g);
  Report report_of(Grading& g) const;

  spec::Task task_;
  std::string task_digest_;  // session/task_digest.h, once per session: every report carries it
  CheckOptions options_;
  std::unique_ptr<engine::Engine> engine_;
  std::unique_ptr<RenderStore> store_;
};

}  // namespace grader::runner
