#include "runner/render_store.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/stage_times.h"
#include "runner/submission_files.h"
#include "scene/mesh.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

std::string mesh_key(const spec::MeshSpec& m) {
  return m.shape + ":" + std::to_string(m.slices) + "x" + std::to_string(m.stacks) + ":" +
         std::to_string(m.divisions) + ":" + std::to_string(m.major) + "," + std::to_string(m.minor) + ":" +
         std::to_string(m.rings) + "x" + std::to_string(m.sides) + ":" + m.file;
}

}  // namespace

engine::ProgramSource program_source(const spec::Task& task, std::string vertex, std::string fragment,
                                     std::string color_output) {
  engine::ProgramSource source{std::move(vertex), std::move(fragment), std::move(color_output), {}, {}, {}, {}};
  const spec::Interface& in = task.interface;
  source.position = {in.position.name, in.position.location};
  source.normal = {in.normal.name, in.normal.location};
  source.texcoord = {in.texcoord.name, in.texcoord.location};
  source.tangent = {in.tangent.name, in.tangent.location};
  return source;
}

RenderStore::RenderStore(const spec::Task& task, engine::Engine& engine, std::vector<plan::Setup> setups,
                         int resolution, const std::string& cache_dir)
    : task_(task),
      engine_(engine),
      renderer_(engine.description()),
      setups_(std::move(setups)),
      resolution_(resolution),
      cache_(cache_dir),
      kept_passes_(setups_.size()) {}

Result<void> RenderStore::load_meshes() {
  std::map<std::string, int> meshes;
  for (const plan::Setup& setup : setups_) {
    const spec::MeshSpec& spec_mesh = task_.scenes[setup.scene].mesh;
    const std::string key = mesh_key(spec_mesh);
    auto found = meshes.find(key);
    if (found == meshes.end()) {
      Result<scene::Mesh> mesh = scene::build_mesh(spec_mesh);
      if (!mesh) {
        const Problem& problem = mesh.error();
        return fail(problem.where, problem.message + " (mesh of scene '" + task_.scenes[setup.scene].name +
                                       "' in " + task_.spec_path + ")");
      }
      found = meshes.emplace(key, engine_.upload_mesh(*mesh)).first;
      mesh_hash_[found->second] = CacheKey().add(*mesh).hex();
    }
    setup_mesh_.push_back(found->second);
  }
  return {};
}

void RenderStore::set_reference(int program, std::string sources) {
  reference_program_ = program;
  reference_sources_ = std::move(sources);
}

CacheKey RenderStore::render_key(const std::string& sources, std::size_t setup, const UniformSet& uniforms,
                                 const char* what) const {
  CacheKey key;
  key.add(std::string("grader render cache ") + std::to_string(kRenderCacheVersion)).add(what);
  key.add(renderer_).add(sources).add(mesh_hash_.at(setup_mesh_[setup])).add(uniforms);
  // What is fed where: the same shaders read other attributes under another binding.
  for (spec::Attribute a : task_.interface.declared_attributes()) {
    const spec::AttributeBinding& b = task_.interface.attribute(a);
    key.add(spec::attribute_key(a)).add(b.name).add(static_cast<std::int64_t>(b.location));
  }
  key.add(static_cast<std::int64_t>(setups_[setup].width))
      .add(static_cast<std::int64_t>(setups_[setup].height));
  return key;
}

Image RenderStore::render_ours(int program, const std::string& sources, std::size_t setup,
                               const UniformSet& uniforms) {
  const CacheKey key = render_key(sources, setup, uniforms, "image");
  StageTimer load_timer(&StageTimes::cache);
  const plan::Setup& size = setups_[setup];
  if (std::optional<Image> cached = cache_.load_image(key);
      cached && cached->width == size.width && cached->height == size.height)
    return std::move(*cached);
  load_timer.stop();
  ++renders_;
  Image image = engine_.render(program, setup_mesh_[setup], uniforms, size.width, size.height);
  StageTimer store_timer(&StageTimes::cache);
  cache_.store_image(key, image);
  return image;
}

const Image& RenderStore::reference_render(std::size_t setup, const plan::Pass& pass) {
  // A prepared pass holds the reference itself (not a copy of it); one lent to a submission
  // is looked for below, and drawn again (or read from disk) only when it is not there either.
  if (auto kept = kept_passes_[setup].find(pass.name); kept != kept_passes_[setup].end())
    return kept->second.reference;
  const auto key = std::make_pair(setup, pass.name);
  auto found = reference_cache_.find(key);
  if (found != reference_cache_.end()) return found->second;
  Image image = render_ours(reference_program_, reference_sources_, setup,
                            plan::pass_uniforms(task_, setups_[setup], pass));
  if (const std::optional<plan::Pass> base = plan::base_pass(task_, pass)) {
    // Where the render is above 1 before its base is taken away, a shader that clamps its
    // output (as a display does) gives less: that much is allowed (sensitivity()).
    std::vector<float> over(image.pixel_count(), 0.0f);
    for (std::size_t i = 0; i < over.size(); ++i)
      for (std::size_t c = 0; c < 3; ++c)
        if (std::isfinite(image.rgba[i * 4 + c])) over[i] = std::max(over[i], image.rgba[i * 4 + c] - 1.0f);
    overshoot_[key] = std::move(over);
    image.subtract(reference_render(setup, *base));
  }
  return reference_cache_.emplace(key, std::move(image)).first->second;
}

const std::vector<float>& RenderStore::sensitivity(std::size_t setup, const plan::Pass& pass) {
  const auto key = std::make_pair(setup, pass.name);
  if (auto found = sensitivity_cache_.find(key); found != sensitivity_cache_.end()) return found->second;
  std::vector<float> result;
  if (pass.kind == plan::PassKind::isolated) {
    reference_render(setup, pass);  // its overshoot, for a pass judged less a base
    const spec::JudgedTerm* judged = task_.judged(pass.terms.front());
    const float degrees =
        judged ? judged->tolerance.sensitivity_degrees : task_.tolerance.sensitivity_degrees;
    const scene::SceneState state = plan::pass_state(task_, setups_[setup], pass);
    // A pass judged less a base (plan::base_pass) is perturbed with its base, each change alike.
    const std::optional<plan::Pass> base = plan::base_pass(task_, pass);
    CacheKey cache_key =
        render_key(reference_sources_, setup, plan::bind(task_.interface, state), "sensitivity");
    if (base) cache_key.add("less " + base->name);
    cache_key.add(&degrees, sizeof degrees);
    StageTimer load_timer(&StageTimes::cache);
    std::optional<std::vector<float>> cached = cache_.load_floats(cache_key);
    load_timer.stop();
    if (cached && cached->size() == static_cast<std::size_t>(setups_[setup].width) * setups_[setup].height) {
      result = std::move(*cached);
    } else {
      std::vector<Image> perturbed;
      auto draw = [&](const scene::SceneState& changed) {
        ++renders_;
        return engine_.render(reference_program_, setup_mesh_[setup], plan::bind(task_.interface, changed),
                              setups_[setup].width, setups_[setup].height);
      };
      for (const scene::SceneState& changed : plan::perturbations(task_, state, degrees))
        perturbed.push_back(draw(changed));
      if (base) {
        const std::vector<scene::SceneState> base_changes =
            plan::perturbations(task_, plan::pass_state(task_, setups_[setup], *base), degrees);
        for (std::size_t i = 0; i < perturbed.size() && i < base_changes.size(); ++i)
          perturbed[i].subtract(draw(base_changes[i]));
      }
      if (!perturbed.empty()) result = judge::sensitivity_image(reference_render(setup, pass), perturbed);
      StageTimer store_timer(&StageTimes::cache);
      cache_.store_floats(cache_key, result);
    }
    if (auto over = overshoot_.find(key); over != overshoot_.end()) {
      if (result.empty()) result.assign(over->second.size(), 0.0f);
      for (std::size_t i = 0; i < result.size() && i < over->second.size(); ++i) result[i] += over->second[i];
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

RenderStore::MistakeProgram& RenderStore::mistake_program(std::size_t mistake) {
  auto program = mistake_programs_.find(mistake);
  if (program == mistake_programs_.end()) {
    // The sources are read now; the program is built only when a render is not on disk.
    auto files = read_task_files(task_, task_.mistakes[mistake].folder, "mistake");
    MistakeProgram entry;
    if (files) {
      entry.sources = (*files)[0] + '\0' + (*files)[1];
      entry.readable = true;
    }
    program = mistake_programs_.emplace(mistake, std::move(entry)).first;
  }
  return program->second;
}

const Image* RenderStore::mistake_render(std::size_t mistake, std::size_t setup, const plan::Pass& pass) {
  MistakeProgram& entry = mistake_program(mistake);
  if (!entry.readable) return nullptr;
  const auto key = std::make_tuple(mistake, setup, pass.name);
  auto found = mistake_cache_.find(key);
  if (found != mistake_cache_.end()) {
    // Used last, dropped last: the renders a diagnosis holds at once are always the newest.
    mistake_order_.splice(mistake_order_.end(), mistake_order_, found->second.second);
    return &found->second.first;
  }
  // A pass judged less a base: the mistake's base first (a copy: keeping the pass's render below
  // may drop it from memory).
  std::optional<Image> base_image;
  if (const std::optional<plan::Pass> base = plan::base_pass(task_, pass)) {
    const Image* drawn = mistake_render(mistake, setup, *base);
    if (drawn == nullptr) return nullptr;
    base_image = *drawn;
  }
  const UniformSet uniforms = plan::pass_uniforms(task_, setups_[setup], pass);
  const CacheKey cache_key = render_key(entry.sources, setup, uniforms, "image");
  StageTimer load_timer(&StageTimes::cache);
  std::optional<Image> image = cache_.load_image(cache_key);
  load_timer.stop();
  if (!image || image->width != setups_[setup].width || image->height != setups_[setup].height) {
    if (entry.id < 0 && !entry.build_failed) {
      const std::size_t split = entry.sources.find('\0');
      const engine::ProgramBuild build = engine_.build_program(
          program_source(task_, entry.sources.substr(0, split), entry.sources.substr(split + 1)));
      entry.id = build.id;
      entry.build_failed = !build.linked;
    }
    if (entry.build_failed) return nullptr;
    ++renders_;
    image =
        engine_.render(entry.id, setup_mesh_[setup], uniforms, setups_[setup].width, setups_[setup].height);
    StageTimer store_timer(&StageTimes::cache);
    cache_.store_image(cache_key, *image);
  }
  if (base_image) image->subtract(*base_image);
  return keep_mistake_render(key, std::move(*image));
}

const Image* RenderStore::submission_render(std::size_t setup, const plan::Pass& pass) {
  if (submission_program_ < 0 || setup >= setups_.size()) return nullptr;
  submission_extra_ = draw_pass(submission_program_, setup, pass, std::nullopt);
  return &submission_extra_;
}

Image RenderStore::draw_pass(int program, std::size_t setup, const plan::Pass& pass,
                             const std::optional<plan::TermScale>& scale) {
  auto draw = [&](const plan::Pass& p) {
    ++renders_;
    return engine_.render(program, setup_mesh_[setup], plan::pass_uniforms(task_, setups_[setup], p, scale),
                          setups_[setup].width, setups_[setup].height);
  };
  // The unswitched term's render is drawn once per submission and setup: it is a pass of its own
  // and the base of the others (kept until give_back, when the program may be released).
  const std::optional<spec::Term> unswitched = spec::unswitched_term(task_);
  const std::optional<plan::Pass> base = plan::base_pass(task_, pass);
  const bool is_base = unswitched && pass.kind == plan::PassKind::isolated && pass.terms.front() == *unswitched;
  if (!base && !is_base) return draw(pass);
  const plan::Pass base_of = base ? *base : pass;
  const BaseKey key{program, setup, scale ? static_cast<int>(scale->term) : -1, scale ? scale->factor : 1.0f};
  auto kept = submission_bases_.find(key);
  if (kept == submission_bases_.end()) kept = submission_bases_.emplace(key, draw(base_of)).first;
  if (is_base) return kept->second;
  Image image = draw(pass);
  image.subtract(kept->second);
  return image;
}

const Image* RenderStore::keep_mistake_render(const MistakeKey& key, Image image) {
  // 64 MiB of mistake renders (about 240 at 128 px), and never fewer than four per setup: a
  // diagnosis holds one mistake's full renders of every setup at once.
  const std::size_t image_bytes = image.rgba.size() * sizeof(float) + image.covered.size();
  const std::size_t kept =
      std::max<std::size_t>((64u << 20) / std::max<std::size_t>(image_bytes, 1), 4 * setups_.size() + 4);
  while (mistake_cache_.size() >= kept && !mistake_order_.empty()) {
    mistake_cache_.erase(mistake_order_.front());
    mistake_order_.pop_front();
  }
  mistake_order_.push_back(key);
  return &mistake_cache_.emplace(key, std::pair{std::move(image), std::prev(mistake_order_.end())})
              .first->second.first;
}

void RenderStore::prepare(std::size_t setup, const plan::Pass& pass) {
  if (kept_passes_[setup].count(pass.name) != 0) return;
  const std::vector<float>& sensitivity_pixels = sensitivity(setup, pass);  // may draw the reference
  reference_render(setup, pass);
  // The reference moves into the pass, which keeps it from now on (reference_render finds it there).
  auto drawn = reference_cache_.extract(std::make_pair(setup, pass.name));
  kept_passes_[setup].emplace(
      pass.name, judge::PassRender{pass, std::move(drawn.mapped()), Image(), sensitivity_pixels});
}

judge::PassRender RenderStore::render_submission(int program, std::size_t setup, const plan::Pass& pass,
                                                 const std::optional<plan::TermScale>& scale) {
  Image submission = draw_pass(program, setup, pass, scale);
  prepare(setup, pass);
  auto kept = kept_passes_[setup].find(pass.name);
  judge::PassRender lent = std::move(kept->second);
  kept_passes_[setup].erase(kept);
  lent.submission = std::move(submission);
  return lent;
}

void RenderStore::give_back(std::vector<judge::SetupRenders>& renders) {
  submission_bases_.clear();
  for (std::size_t s = 0; s < renders.size() && s < kept_passes_.size(); ++s)
    for (judge::PassRender& pass : renders[s].passes) {
      pass.submission = Image();
      const std::string name = pass.pass.name;
      kept_passes_[s].insert_or_assign(name, std::move(pass));
    }
  renders.clear();
}

}  // namespace grader::runner
