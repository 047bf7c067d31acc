// Every draw a session makes: the reference and its perturbations (the sensitivity), the
// library's mistakes, and the submission's own passes. The grader's own programs' renders are
// kept in memory and on disk (session/render_cache.h), so no reference is drawn twice across a
// class or across runs; the submission's are counted (Report::renders).
#pragma once

#include <cstddef>
#include <expected>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "engine/engine.h"
#include "grader/grader.h"
#include "judge/diagnose.h"
#include "judge/judge.h"
#include "plan/plan.h"
#include "scene/mesh.h"
#include "session/render_cache.h"

namespace grader::runner {

// A program's sources as the engine takes them, with the task's attributes ([interface.attributes]).
engine::ProgramSource program_source(const spec::Task& task, std::string vertex, std::string fragment,
                                     std::string color_output = "");

class RenderStore final : public judge::MistakeRenders {
 public:
  // \param engine      draws; must outlive the store
  // \param setups      each drawn at its own size (plan::Setup::width, height)
  // \param resolution  the size the task is graded at (the task's, or the command line's)
  // \param cache_dir   where renders of the grader's own programs are kept; empty: nowhere
  RenderStore(const spec::Task& task, engine::Engine& engine, std::vector<plan::Setup> setups, int resolution,
              const std::string& cache_dir);

  // Uploads each scene's mesh, once per distinct description. The error names the scene.
  Result<void> load_meshes();
  // The reference program (built by the caller) and its sources, vertex '\0' fragment.
  void set_reference(int program, std::string sources);

  const std::vector<plan::Setup>& setups() const { return setups_; }
  int resolution() const { return resolution_; }
  const RenderCache& cache() const { return cache_; }
  // The engine's description, as reports name the renderer.
  const std::string& renderer() const { return renderer_; }

  // The reference solution's render of one pass (drawn once, then kept).
  const Image& reference_render(std::size_t setup, const plan::Pass& pass);
  // How much the reference's render of a pass changes under small perturbations of its inputs
  // (plan::perturbations): measured for each term alone, summed for full and pair renders.
  const std::vector<float>& sensitivity(std::size_t setup, const plan::Pass& pass);
  const Image* mistake_render(std::size_t mistake, const std::string& value, std::size_t setup,
                              const plan::Pass& pass) override;
  // Draws the program that set_submission_program() names (nullptr when none is).
  const Image* submission_render(std::size_t setup, const plan::Pass& pass) override;
  // The submission a diagnosis may draw more of; -1: none.
  void set_submission_program(int program) { submission_program_ = program; }

  // Makes now what each submission's render of this pass will be judged against (the reference,
  // its sensitivity, what the judge derives from them), so that no check pays for it.
  void prepare(std::size_t setup, const plan::Pass& pass);
  // A pass of the submission's `program`, drawn, with what the judge derived from the reference
  // (judge::PassRender) lent for the submission; give_back() returns the lent parts, so they are
  // made once per session.
  // With `scale`, the submission's term is scaled (plan::pass_state) in this render.
  judge::PassRender render_submission(int program, std::size_t setup, const plan::Pass& pass,
                                      const std::optional<plan::TermScale>& scale = std::nullopt);
  void give_back(std::vector<judge::SetupRenders>& renders);

  // The CPU oracle's render of one term alone in a setup, with the exponent `shininess` (for a
  // highlight whose exponent each student picks: [interface] free).
  Image oracle_term(std::size_t setup, spec::Term term, float shininess);

  // Draws since the last reset_count() (a render read from disk is not one).
  std::size_t renders() const { return renders_; }
  void reset_count() { renders_ = 0; }

 private:
  // Bump when the engine's output for the same inputs changes (it is part of every cache key).
  // 2: normals fed with w = 0, texture coordinates and tangents fed.
  static constexpr int kRenderCacheVersion = 2;
  CacheKey render_key(const std::string& sources, std::size_t setup, const UniformSet& uniforms,
                      const char* what) const;
  // A submission's render of a pass, less its base (plan::base_pass), drawn now.
  Image draw_pass(int program, std::size_t setup, const plan::Pass& pass,
                  const std::optional<plan::TermScale>& scale);
  // One program's render of the terms no uniform switches off (plan::held_pass), and with several
  // such terms what is left of it where the light is moved (plan::light_probes: the part that does
  // not change with the light) and where the eye is (plan::view_probes: all but the highlight).
  struct HeldRenders {
    Image held;
    std::optional<Image> light_probe, view_probe;
    std::vector<Image> light_probes, view_probes;  // the reference's: each probe's render
  };
  using Draw = std::function<Image(const UniformSet&)>;
  // With `reference` (the reference's own), a pixel where a program's light-independent part is
  // not the same under every light that leaves it alone takes the reference's part.
  HeldRenders held_renders(std::size_t setup, const Draw& draw, const std::optional<plan::TermScale>& scale,
                           const HeldRenders* reference);
  const HeldRenders& reference_held(std::size_t setup);
  // The part of the held render that is `term` (docs/judging.md section 13).
  Image held_part(const HeldRenders& held, spec::Term term) const;
  // The image a pass is judged on: the program's render of it (`drawn`; none for a pass made of
  // held parts alone), less the held render, with the held parts of its own terms added back.
  Image judged_image(const plan::Pass& pass, const Image* drawn, const HeldRenders& held) const;
  // Per setup and pixel, which probes (bits) leave what a held part needs, by the CPU oracle:
  // `dark`, the light probes under which there is no diffuse term and no highlight (below
  // kDark); `front`, the held render (bit 0) and the eye probes (bits 1..17) whose eye the
  // surface faces there (a cosine above kFacing). Empty where no held term needs them.
  struct ProbeBits {
    std::vector<std::uint32_t> dark, front;
  };
  const ProbeBits& probe_bits(std::size_t setup);
  static constexpr float kDark = 1e-4f;
  static constexpr float kFacing = 0.1f;  // the cosine an eye probe must make with the normal
  std::map<std::size_t, ProbeBits> probe_bits_;
  std::map<int, scene::Mesh> cpu_meshes_;  // engine mesh -> the mesh, for the oracle's probe choice
  std::map<std::size_t, HeldRenders> reference_held_;  // per setup
  // A render of one of the grader's own programs, through the disk cache.
  Image render_ours(int program, const std::string& sources, std::size_t setup, const UniformSet& uniforms);

  const spec::Task& task_;
  engine::Engine& engine_;
  std::string renderer_;  // the engine's description, part of every cache key
  std::vector<plan::Setup> setups_;
  int resolution_;
  RenderCache cache_;
  int reference_program_ = -1;
  std::string reference_sources_;
  std::vector<int> setup_mesh_;           // engine mesh per setup
  std::map<int, std::string> mesh_hash_;  // engine mesh -> content hash
  // The reference's renders not (or no longer) held by a prepared pass in kept_passes_.
  std::map<std::pair<std::size_t, std::string>, Image> reference_cache_;
  std::map<std::pair<std::size_t, std::string>, std::vector<float>> sensitivity_cache_;
  // Per pass judged less a base: how far above 1 the reference's render is before the base is
  // taken away (per pixel, the largest channel), which sensitivity() allows.
  std::map<std::pair<std::size_t, std::string>, std::vector<float>> overshoot_;
  // Per setup, the passes judged so far (reference, sensitivity and what the judge derives from
  // them), by name; lent to each submission (render_submission, give_back).
  std::vector<std::map<std::string, judge::PassRender>> kept_passes_;
  struct MistakeProgram {
    std::string sources;  // vertex '\0' fragment
    bool readable = false;
    int id = -1;  // built on the first render that is not cached
    bool build_failed = false;
  };
  // By mistake and, for a parameter of words, the word (a number is a uniform of one program).
  std::map<std::pair<std::size_t, std::string>, MistakeProgram> mistake_programs_;
  // A mistake's sources, read on first use (the program is built on its first render not on disk).
  MistakeProgram& mistake_program(std::size_t mistake, const std::string& value);
  // The library mistakes' renders in memory, oldest dropped past a budget (the disk cache keeps
  // them all): a worker would otherwise hold hundreds of them for the whole class.
  using MistakeKey = std::tuple<std::size_t, std::string, std::size_t, std::string>;
  std::list<MistakeKey> mistake_order_;  // least recently used first
  std::map<MistakeKey, std::pair<Image, std::list<MistakeKey>::iterator>> mistake_cache_;
  // Keeps a mistake's render in memory, dropping the least recently used past the budget.
  const Image* keep_mistake_render(const MistakeKey& key, Image image);
  int submission_program_ = -1;
  Image submission_extra_;  // the last submission_render()
  // The submission's held renders, per program, setup and scale (term, factor), drawn once for
  // the held terms' passes and the passes judged less them; dropped by give_back().
  using BaseKey = std::tuple<int, std::size_t, int, float>;
  std::map<BaseKey, HeldRenders> submission_bases_;
  std::size_t renders_ = 0;
};

}  // namespace grader::runner
