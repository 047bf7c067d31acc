// A grading session: one task, one engine, the reference program and meshes built once, and
// the reference renders cached, so that many submissions cost only their own renders.
#pragma once

#include <list>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "engine/engine.h"
#include "grader/grader.h"
#include "judge/judge.h"
#include "plan/plan.h"
#include "runner/render_cache.h"

namespace grader::runner {

class Session {
 public:
  static std::expected<std::unique_ptr<Session>, GraderError> open(const spec::Task& task,
                                                                   const CheckOptions& options);
  Report check(const Submission& submission) { return check(submission, options_.out_dir); }
  // The same, with the images (CheckOptions::images) written to `out_dir` (none when empty).
  Report check(const Submission& submission, const std::string& out_dir);
  const std::string& renderer() const { return renderer_; }
  const RenderCache& cache() const { return cache_; }
  const std::vector<plan::Setup>& setups() const { return setups_; }
  int resolution() const { return width_; }
  // The reference solution's render of one pass (rendered once, then cached).
  const Image& reference_render(std::size_t setup, const plan::Pass& pass);
  // How much the reference's render of a pass changes under small perturbations of its inputs
  // (plan::perturbations): measured for each term alone, summed for full and pair renders.
  const std::vector<float>& sensitivity(std::size_t setup, const plan::Pass& pass);

 private:
  Session(const spec::Task& task, const CheckOptions& options)
      : task_(task), options_(options), cache_(options.cache_dir) {}
  // Bump when the engine's output for the same inputs changes (it is part of every cache key).
  static constexpr int kRenderCacheVersion = 1;
  CacheKey render_key(const std::string& sources, std::size_t setup, const UniformSet& uniforms,
                      const char* what) const;
  // A render of one of the grader's own programs, through the disk cache.
  Image render_ours(int program, const std::string& sources, std::size_t setup, const UniformSet& uniforms);
  // A library mistake's render, or nullptr when its shaders do not build.
  const Image* mistake_render(std::size_t mistake, std::size_t setup, const plan::Pass& pass);
  void diagnose(Report& report, const std::vector<judge::SetupRenders>& renders);
  Report grade_program(Report report, int program, const std::string& out_dir);

  spec::Task task_;
  CheckOptions options_;
  std::unique_ptr<engine::Engine> engine_;
  std::string renderer_;
  int width_ = 0, height_ = 0;
  int reference_program_ = -1;
  std::vector<plan::Setup> setups_;
  std::vector<int> setup_mesh_;  // engine mesh per setup
  std::map<std::pair<std::size_t, std::string>, Image> reference_cache_;
  // Per setup, the passes judged so far (reference, sensitivity and what the judge derives from
  // them), by name; lent to each submission's judgement (grade_program).
  std::vector<std::map<std::string, judge::PassRender>> kept_passes_;
  std::map<std::pair<std::size_t, std::string>, std::vector<float>> sensitivity_cache_;
  struct MistakeProgram {
    std::string sources;  // vertex '\0' fragment
    bool readable = false;
    int id = -1;  // built on the first render that is not cached
    bool build_failed = false;
  };
  std::map<std::size_t, MistakeProgram> mistake_programs_;
  RenderCache cache_;
  std::string reference_sources_;
  std::map<int, std::string> mesh_hash_;  // engine mesh -> content hash
  // The library mistakes' renders in memory, oldest dropped past a budget (the disk cache keeps
  // them all): a worker would otherwise hold hundreds of them for the whole class.
  using MistakeKey = std::tuple<std::size_t, std::size_t, std::string>;
  std::list<MistakeKey> mistake_order_;  // least recently used first
  std::map<MistakeKey, std::pair<Image, std::list<MistakeKey>::iterator>> mistake_cache_;
  std::size_t renders_ = 0;
};

}  // namespace grader::runner
