// Every draw of a session and what is kept of it (render_store.h): the reference's renders and
// their sensitivity, the submission's, the library mistakes', the held split by moving the light
// and the eye, and the caches. One thing: where renders come from.
#include "session/render_store.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "core/stage_times.h"
#include "oracle/oracle.h"
#include "scene/mesh.h"
#include "session/submission_files.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

// Whether no uniform switches `term` off (spec::unswitched_terms).
bool is_held(const spec::Task& task, spec::Term term) {
  const std::vector<spec::Term> held = spec::unswitched_terms(task);
  return std::find(held.begin(), held.end(), term) != held.end();
}

std::string mesh_key(const spec::MeshSpec& m) {
  return m.shape + ":" + std::to_string(m.slices) + "x" + std::to_string(m.stacks) + ":" +
         std::to_string(m.divisions) + ":" + std::to_string(m.major) + "," + std::to_string(m.minor) + ":" +
         std::to_string(m.rings) + "x" + std::to_string(m.sides) + ":" + std::to_string(m.offset.x) + "," +
         std::to_string(m.offset.y) + "," + std::to_string(m.offset.z) + ":" + m.file;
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
      // The oracle picks the probes' pixels when several terms are held in the shader, and draws
      // the highlights a free exponent is fitted to.
      if (spec::unswitched_terms(task_).size() >= 2 || task_.interface.is_free(spec::Role::shininess))
        cpu_meshes_.emplace(found->second, std::move(*mesh));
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
  const std::optional<plan::Pass> base = plan::base_pass(task_, pass);
  const std::vector<spec::Term> parts = plan::held_parts(task_, pass);
  if (!base && parts.empty()) {
    Image image = render_ours(reference_program_, reference_sources_, setup,
                              plan::pass_uniforms(task_, setups_[setup], pass));
    return reference_cache_.emplace(key, std::move(image)).first->second;
  }
  const HeldRenders& held = reference_held(setup);
  std::optional<Image> drawn;
  if (base)
    drawn = render_ours(reference_program_, reference_sources_, setup, plan::pass_uniforms(task_, setups_[setup], pass));
  // Where the render is above 1 before the held render is taken away, a shader that clamps its
  // output (as a display does) gives less: that much is allowed (sensitivity()).
  const Image& whole = drawn ? *drawn : held.held;
  std::vector<float> over(whole.pixel_count(), 0.0f);
  for (std::size_t i = 0; i < over.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c)
      if (std::isfinite(whole.rgba[i * 4 + c])) over[i] = std::max(over[i], whole.rgba[i * 4 + c] - 1.0f);
  overshoot_[key] = std::move(over);
  return reference_cache_.emplace(key, judged_image(pass, drawn ? &*drawn : nullptr, held)).first->second;
}

const RenderStore::HeldRenders& RenderStore::reference_held(std::size_t setup) {
  auto held = reference_held_.find(setup);
  if (held == reference_held_.end()) {
    const Draw draw = [&](const UniformSet& u) { return render_ours(reference_program_, reference_sources_, setup, u); };
    held = reference_held_.emplace(setup, held_renders(setup, draw, std::nullopt, nullptr)).first;
  }
  return held->second;
}

const RenderStore::ProbeBits& RenderStore::probe_bits(std::size_t setup) {
  if (auto found = probe_bits_.find(setup); found != probe_bits_.end()) return found->second;
  const plan::Setup& s = setups_[setup];
  const scene::SceneState held = plan::pass_state(task_, s, *plan::held_pass(task_));
  const scene::Mesh& mesh = cpu_meshes_.at(setup_mesh_[setup]);
  // Per pixel, bit p where the oracle's render of `terms` under states[p] is dark (the least lit
  // one where none quite is: never on the shipped scenes).
  auto dark_under = [&](const std::vector<scene::SceneState>& states, const std::vector<spec::Term>& terms) {
    const std::size_t pixels = static_cast<std::size_t>(s.width) * s.height;
    std::vector<float> least(pixels, std::numeric_limits<float>::infinity());
    std::vector<std::uint32_t> dark(pixels, 0), darkest(pixels, 0);
    for (std::size_t p = 0; p < states.size() && p < 32; ++p) {
      const Image lit = oracle::render(task_, mesh, plan::with_terms(task_, states[p], terms), s.width, s.height);
      for (std::size_t i = 0; i < pixels; ++i) {
        const float sum = lit.rgba[i * 4] + lit.rgba[i * 4 + 1] + lit.rgba[i * 4 + 2];
        if (sum <= kDark) dark[i] |= 1u << p;
        if (sum < least[i]) {
          least[i] = sum;
          darkest[i] = 1u << p;
        }
      }
    }
    for (std::size_t i = 0; i < pixels; ++i)
      if (dark[i] == 0) dark[i] = darkest[i];
    return dark;
  };
  ProbeBits bits;
  if (is_held(task_, spec::Term::ambient) || is_held(task_, spec::Term::emission))
    bits.dark = dark_under(plan::light_probes(held), {spec::Term::diffuse, spec::Term::specular});
  if (is_held(task_, spec::Term::specular)) {
    // The held render, and the eye probes whose eye the surface faces there, not at grazing
    // angles (kFacing): seen from behind or along its surface a point looks as no camera shows
    // it, and a program that turns its normals toward the eye (two-sided lighting) is right to
    // light it otherwise.
    const oracle::Surface surface = oracle::surface(task_, mesh, held, s.width, s.height);
    const std::vector<glm::vec3> eyes = plan::view_probe_eyes(held);
    bits.front.assign(surface.covered.size(), 1u);
    for (std::size_t i = 0; i < surface.covered.size(); ++i)
      for (std::size_t e = 0; e < eyes.size() && e < 31; ++e)
        if (surface.covered[i] != 0 &&
            glm::dot(glm::normalize(eyes[e] - surface.position[i]), surface.normal[i]) > kFacing)
          bits.front[i] |= 1u << (e + 1);
  }
  return probe_bits_.emplace(setup, std::move(bits)).first->second;
}

Image RenderStore::oracle_term(std::size_t setup, spec::Term term, float shininess) {
  const plan::Setup& s = setups_[setup];
  scene::SceneState state = plan::with_terms(task_, plan::pass_state(task_, s, plan::isolated_pass(term)), {term});
  state.material.shininess = shininess;
  return oracle::render(task_, cpu_meshes_.at(setup_mesh_[setup]), state, s.width, s.height);
}

namespace {

// Per pixel and channel, the least of `drawn` over the renders whose bit is set in `dark` there.
// With the reference's renders and part (`reference`, `reference_part`), a pixel where the
// program's difference from the reference is not the same under each of them (by more than
// `tolerance`, or NaN, or fewer than two to compare) takes the reference's part instead.
Image least_where_dark(const std::vector<Image>& drawn, const std::vector<std::uint32_t>& dark,
                       const std::vector<Image>* reference, const Image* reference_part, float tolerance) {
  Image image = drawn.front();
  for (std::size_t i = 0; i < image.pixel_count() && i < dark.size(); ++i) {
    float low[3] = {INFINITY, INFINITY, INFINITY};
    float change_low[3] = {INFINITY, INFINITY, INFINITY}, change_high[3] = {-INFINITY, -INFINITY, -INFINITY};
    std::size_t count = 0;
    bool nan = false;
    for (std::size_t p = 0; p < drawn.size() && p < 32; ++p) {
      if ((dark[i] & (1u << p)) == 0 || drawn[p].pixel_count() != image.pixel_count()) continue;
      ++count;
      for (std::size_t c = 0; c < 3; ++c) {
        const float value = drawn[p].rgba[i * 4 + c];
        nan = nan || std::isnan(value);
        low[c] = std::fmin(low[c], value);
        if (reference == nullptr || p >= reference->size()) continue;
        const float change = value - (*reference)[p].rgba[i * 4 + c];
        change_low[c] = std::fmin(change_low[c], change);
        change_high[c] = std::fmax(change_high[c], change);
      }
    }
    if (count == 0) continue;
    bool same = count >= 2 && !nan;  // one render alone cannot show that the part stays the same
    for (std::size_t c = 0; c < 3; ++c) same = same && !(change_high[c] - change_low[c] > tolerance);
    for (std::size_t c = 0; c < 3; ++c)
      image.rgba[i * 4 + c] = reference == nullptr || same ? low[c] : reference_part->rgba[i * 4 + c];
  }
  return image;
}

// Per pixel and channel, the least of `drawn`, the held render and its renders with the eye
// moved: a highlight adds light and is dark in one of them, while the other terms stay as they
// are. Two exceptions, with the reference's renders and part (`reference`, `reference_part`): a
// NaN in any takes the reference's part (the NaN shows in the highlight, the held render less
// this); and where the program differs from the reference by the same amount (within
// `tolerance`) in the held render and in every other from an eye in front of the surface there
// (`front` bits), its highlight is the reference's and its part is the reference's plus that
// amount, whatever it shows seen from behind (a normal turned toward the eye is right).
Image least_over_eyes(const std::vector<Image>& drawn, const std::vector<std::uint32_t>& front,
                      const std::vector<Image>* reference, const Image* reference_part, float tolerance) {
  Image image = drawn.front();
  for (std::size_t i = 0; i < image.pixel_count() && i < front.size(); ++i) {
    bool nan = false;
    float low[3] = {INFINITY, INFINITY, INFINITY};
    float change_low[3] = {INFINITY, INFINITY, INFINITY}, change_high[3] = {-INFINITY, -INFINITY, -INFINITY};
    std::size_t in_front = 0;
    for (std::size_t p = 0; p < drawn.size(); ++p) {
      if (drawn[p].pixel_count() != image.pixel_count()) continue;
      const bool compared = reference != nullptr && p < reference->size() && p < 32 && (front[i] & (1u << p)) != 0;
      in_front += compared ? 1 : 0;
      for (std::size_t c = 0; c < 3; ++c) {
        const float value = drawn[p].rgba[i * 4 + c];
        nan = nan || std::isnan(value);
        low[c] = std::fmin(low[c], value);
        if (!compared) continue;
        const float change = value - (*reference)[p].rgba[i * 4 + c];
        change_low[c] = std::fmin(change_low[c], change);
        change_high[c] = std::fmax(change_high[c], change);
      }
    }
    bool same = in_front >= 2;
    for (std::size_t c = 0; c < 3; ++c) same = same && change_high[c] - change_low[c] <= tolerance;
    for (std::size_t c = 0; c < 3; ++c) {
      float& out = image.rgba[i * 4 + c];
      if (reference == nullptr) out = low[c];
      else if (nan) out = reference_part->rgba[i * 4 + c];
      else if (same) out = reference_part->rgba[i * 4 + c] + (drawn.front().rgba[i * 4 + c] - reference->front().rgba[i * 4 + c]);
      else out = low[c];
    }
  }
  return image;
}

}  // namespace

RenderStore::HeldRenders RenderStore::held_renders(std::size_t setup, const Draw& draw,
                                                   const std::optional<plan::TermScale>& scale,
                                                   const HeldRenders* reference) {
  const scene::SceneState state = plan::pass_state(task_, setups_[setup], *plan::held_pass(task_), scale);
  HeldRenders out;
  out.held = draw(plan::bind(task_.interface, state));
  if (spec::unswitched_terms(task_).size() < 2) return out;
  const ProbeBits& bits = probe_bits(setup);
  if (!bits.dark.empty()) {
    // Per pixel, the light probes the oracle finds dark there: under each, what is left is the
    // part that does not change with the light, so they agree; the least of them is taken (a
    // light-dependent term adds light, if it adds any). A program's difference from the
    // reference there is the same under each, unless its light-dependent terms are wrong (a
    // diffuse term below zero, a highlight where the model has none): there the reference's part
    // stands in for its own, and the error shows in the terms it belongs to.
    std::vector<Image> drawn;
    for (const scene::SceneState& probe : plan::light_probes(state)) drawn.push_back(draw(plan::bind(task_.interface, probe)));
    const spec::Term term = is_held(task_, spec::Term::ambient) ? spec::Term::ambient : spec::Term::emission;
    out.light_probe = least_where_dark(drawn, bits.dark, reference ? &reference->light_probes : nullptr,
                                       reference ? &*reference->light_probe : nullptr,
                                       task_.judged(term)->tolerance.absolute);
    if (reference == nullptr) out.light_probes = std::move(drawn);  // for the others' comparison
  }
  if (!bits.front.empty()) {
    // Per pixel, the least of the held render and its renders with the eye moved (least_over_eyes:
    // a highlight adds light, the other terms stay as they are), but for a NaN and for a program
    // that differs from the reference alike from every eye in front of the surface.
    std::vector<Image> drawn = {out.held};
    for (const scene::SceneState& probe : plan::view_probes(state)) drawn.push_back(draw(plan::bind(task_.interface, probe)));
    out.view_probe = least_over_eyes(drawn, bits.front, reference ? &reference->view_probes : nullptr,
                                     reference ? &*reference->view_probe : nullptr,
                                     task_.judged(spec::Term::specular)->tolerance.absolute);
    if (reference == nullptr) out.view_probes = std::move(drawn);
  }
  return out;
}

Image RenderStore::held_part(const HeldRenders& held, spec::Term term) const {
  const std::vector<spec::Term> unswitched = spec::unswitched_terms(task_);
  if (unswitched.size() < 2) return held.held;
  switch (term) {
    case spec::Term::ambient:
    case spec::Term::emission:
      return *held.light_probe;  // what does not change with the light
    case spec::Term::specular: {
      Image image = held.held;  // less what has no highlight
      image.subtract(*held.view_probe);
      return image;
    }
    default: {
      Image image = held.view_probe ? *held.view_probe : held.held;
      if (held.light_probe) image.subtract(*held.light_probe);
      return image;
    }
  }
}

Image RenderStore::judged_image(const plan::Pass& pass, const Image* drawn, const HeldRenders& held) const {
  Image image;
  if (drawn != nullptr) {
    image = *drawn;
    image.subtract(held.held);
  }
  for (spec::Term term : plan::held_parts(task_, pass)) {
    if (image.pixel_count() == 0) image = held_part(held, term);
    else image.add(held_part(held, term));
  }
  return image;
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
      // A pass made of held parts changes as the held render does: that render is what is perturbed.
      const bool from_held = !base && !plan::held_parts(task_, pass).empty();
      if (!perturbed.empty())
        result = judge::sensitivity_image(from_held ? reference_held(setup).held : reference_render(setup, pass),
                                          perturbed);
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

namespace {
// A numeric parameter is a uniform of the grader's, so that a fit over its values builds one
// program: the mistake's macro names it.
constexpr const char* kParameterUniform = "grader_parameter";
}  // namespace

RenderStore::MistakeProgram& RenderStore::mistake_program(std::size_t mistake, const std::string& value) {
  const spec::Mistake& m = task_.mistakes[mistake];
  // Words each build a program of their own; a number is set as a uniform of the one program.
  const std::string variant = m.parameter && !m.parameter->numeric ? value : std::string();
  auto program = mistake_programs_.find({mistake, variant});
  if (program == mistake_programs_.end()) {
    // The sources are read now; the program is built only when a render is not on disk. A
    // number's macro names the uniform, declared beside it (highp: a GLSL ES fragment shader has
    // no default float precision before its own line).
    const bool numeric = m.parameter && m.parameter->numeric;
    auto files = read_mistake_files(task_, m, numeric ? std::string(kParameterUniform) : value);
    MistakeProgram entry;
    if (files) {
      if (numeric)
        for (std::string& text : *files)
          text = insert_after_version(text, std::string("uniform highp float ") + kParameterUniform + ";\n");
      entry.sources = (*files)[0] + '\0' + (*files)[1];
      entry.readable = true;
    }
    program = mistake_programs_.emplace(std::make_pair(mistake, variant), std::move(entry)).first;
  }
  return program->second;
}

const Image* RenderStore::mistake_render(std::size_t mistake, const std::string& value, std::size_t setup,
                                         const plan::Pass& pass) {
  MistakeProgram& entry = mistake_program(mistake, value);
  if (!entry.readable) return nullptr;
  const spec::Mistake& m = task_.mistakes[mistake];
  const bool numeric = m.parameter && m.parameter->numeric;
  const float number = numeric ? std::strtof(spec::parameter_value(*m.parameter, value).c_str(), nullptr) : 0.0f;
  const auto key = std::make_tuple(mistake, value, setup, pass.name);
  auto found = mistake_cache_.find(key);
  if (found != mistake_cache_.end()) {
    // Used last, dropped last: the renders a diagnosis holds at once are always the newest.
    mistake_order_.splice(mistake_order_.end(), mistake_order_, found->second.second);
    return &found->second.first;
  }
  auto draw = [&](UniformSet uniforms) -> std::optional<Image> {
    if (numeric) set_uniform(uniforms, kParameterUniform, number);
    const CacheKey cache_key = render_key(entry.sources, setup, uniforms, "image");
    StageTimer load_timer(&StageTimes::cache);
    std::optional<Image> image = cache_.load_image(cache_key);
    load_timer.stop();
    if (image && image->width == setups_[setup].width && image->height == setups_[setup].height) return image;
    if (entry.id < 0 && !entry.build_failed) {
      const std::size_t split = entry.sources.find('\0');
      const engine::ProgramBuild build = engine_.build_program(
          program_source(task_, entry.sources.substr(0, split), entry.sources.substr(split + 1)));
      entry.id = build.id;
      entry.build_failed = !build.linked;
    }
    if (entry.build_failed) return std::nullopt;
    ++renders_;
    image = engine_.render(entry.id, setup_mesh_[setup], uniforms, setups_[setup].width, setups_[setup].height);
    StageTimer store_timer(&StageTimes::cache);
    cache_.store_image(cache_key, *image);
    return image;
  };
  const std::optional<plan::Pass> base = plan::base_pass(task_, pass);
  if (!base && plan::held_parts(task_, pass).empty()) {
    std::optional<Image> image = draw(plan::pass_uniforms(task_, setups_[setup], pass));
    return image ? keep_mistake_render(key, std::move(*image)) : nullptr;
  }
  // A pass judged from the held render: the mistake's held renders first (from disk, after the
  // first time; a program that does not build has none).
  bool built = true;
  const Draw draw_or_blank = [&](const UniformSet& uniforms) {
    std::optional<Image> image = draw(uniforms);
    built = built && image.has_value();
    return image ? std::move(*image) : Image();
  };
  const HeldRenders held = held_renders(setup, draw_or_blank, std::nullopt, &reference_held(setup));
  std::optional<Image> drawn;
  if (base && built) drawn = draw(plan::pass_uniforms(task_, setups_[setup], pass));
  if (!built || (base && !drawn)) return nullptr;
  return keep_mistake_render(key, judged_image(pass, drawn ? &*drawn : nullptr, held));
}

const Image* RenderStore::submission_render(std::size_t setup, const plan::Pass& pass) {
  if (submission_program_ < 0 || setup >= setups_.size()) return nullptr;
  submission_extra_ = draw_pass(submission_program_, setup, pass, std::nullopt);
  return &submission_extra_;
}

Image RenderStore::draw_pass(int program, std::size_t setup, const plan::Pass& pass,
                             const std::optional<plan::TermScale>& scale) {
  const Draw draw = [&](const UniformSet& uniforms) {
    ++renders_;
    return engine_.render(program, setup_mesh_[setup], uniforms, setups_[setup].width, setups_[setup].height);
  };
  // The held renders are drawn once per submission and setup: the held terms' passes are made of
  // them and the others are judged less them (kept until give_back, when the program may be
  // released). With one held term its own pass is that render.
  const std::optional<plan::Pass> held_pass = plan::held_pass(task_);
  const std::optional<plan::Pass> base = plan::base_pass(task_, pass);
  const std::vector<spec::Term> parts = plan::held_parts(task_, pass);
  const bool is_held = held_pass && pass.kind == held_pass->kind && pass.name == held_pass->name;
  if (!base && parts.empty() && !is_held) return draw(plan::pass_uniforms(task_, setups_[setup], pass, scale));
  const BaseKey key{program, setup, scale ? static_cast<int>(scale->term) : -1, scale ? scale->factor : 1.0f};
  auto kept = submission_bases_.find(key);
  if (kept == submission_bases_.end())
    kept = submission_bases_.emplace(key, held_renders(setup, draw, scale, &reference_held(setup))).first;
  if (is_held) return kept->second.held;
  std::optional<Image> drawn;
  if (base) drawn = draw(plan::pass_uniforms(task_, setups_[setup], pass, scale));
  return judged_image(pass, drawn ? &*drawn : nullptr, kept->second);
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
