#include "runner/free_exponent.h"

#include <algorithm>
#include <cmath>

#include "judge/compare.h"
#include "judge/rules.h"

namespace grader::runner {
namespace {

// The factor that brings `oracle` closest to `submission` (least squares over finite covered
// pixels and channels), and the squared error left.
std::pair<double, double> fitted(const Image& oracle, const Image& submission, bool free_strength) {
  double oo = 0, os = 0, ss = 0;
  for (std::size_t i = 0; i < oracle.pixel_count() && i < submission.pixel_count(); ++i) {
    if (!oracle.covered[i] || !submission.covered[i]) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      const double o = oracle.rgba[i * 4 + c], s = submission.rgba[i * 4 + c];
      if (!std::isfinite(o) || !std::isfinite(s)) continue;
      oo += o * o, os += o * s, ss += s * s;
    }
  }
  const double k = free_strength ? (oo > 0 ? std::max(os / oo, 0.0) : 1.0) : 1.0;
  return {k, ss - 2 * k * os + k * k * oo};
}

}  // namespace

bool free_exponent(const spec::Task& task) {
  const std::vector<spec::Role>& free = task.interface.free;
  return std::find(free.begin(), free.end(), spec::Role::shininess) != free.end();
}

bool fit_free_exponent(const spec::Task& task, RenderStore& store, const std::vector<judge::SetupRenders>& renders,
                       judge::Judgement& judgement) {
  if (!free_exponent(task)) return false;
  auto verdict = std::find_if(judgement.terms.begin(), judgement.terms.end(),
                              [](const judge::TermVerdict& v) { return v.term == spec::Term::specular; });
  if (verdict == judgement.terms.end() || verdict->status != judge::Status::wrong ||
      verdict->how == TermFault::nan || verdict->how == TermFault::negative)
    return false;
  const std::vector<spec::Role>& free = task.interface.free;
  const bool free_strength = std::find(free.begin(), free.end(), spec::Role::ks) != free.end();
  // The submission's highlight in each setup (its specular render, as judged).
  std::vector<std::pair<std::size_t, const judge::PassRender*>> parts;
  for (std::size_t s = 0; s < renders.size(); ++s)
    if (const judge::PassRender* render = renders[s].find("specular")) parts.emplace_back(s, render);
  if (parts.empty()) return false;
  // The error over every setup at exponent `p`, each setup's factor fitted.
  auto error_at = [&](double p, std::vector<double>* factors) {
    double sum = 0;
    for (const auto& [s, render] : parts) {
      const auto [k, e] = fitted(store.oracle_term(s, spec::Term::specular, static_cast<float>(p)), render->submission,
                                 free_strength);
      sum += e;
      if (factors != nullptr) factors->push_back(k);
    }
    return sum;
  };
  // A coarse search over exponents 1 to 1024 (a ratio of 1.5 apart), then golden sections on
  // the logarithm around the best.
  double best = 1, best_error = INFINITY;
  for (double p = 1; p <= 1024; p *= 1.5)
    if (const double e = error_at(p, nullptr); e < best_error) best = p, best_error = e;
  double low = std::log(best / 1.5), high = std::log(best * 1.5);
  const double golden = (std::sqrt(5.0) - 1) / 2;
  for (int step = 0; step < 10; ++step) {
    const double a = high - golden * (high - low), b = low + golden * (high - low);
    if (error_at(std::exp(a), nullptr) < error_at(std::exp(b), nullptr)) high = b;
    else low = a;
  }
  const double exponent = std::exp((low + high) / 2);
  std::vector<double> factors;
  error_at(exponent, &factors);
  // One strength everywhere, within 5%; the fitted highlight within tolerance in every setup.
  const auto [least, most] = std::minmax_element(factors.begin(), factors.end());
  if (*most > *least * 1.05 + 1e-6) return false;
  const spec::Tolerance& tolerance = judge::tolerance_of(task, spec::Term::specular);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& [s, render] = parts[i];
    Image expected = store.oracle_term(s, spec::Term::specular, static_cast<float>(exponent));
    for (std::size_t p = 0; p < expected.pixel_count(); ++p)
      for (std::size_t c = 0; c < 3; ++c) expected.rgba[p * 4 + c] *= static_cast<float>(factors[i]);
    const std::vector<float> pixels = judge::tolerance_image(expected, tolerance, render->sensitivity);
    judge::CompareInputs inputs{&expected, &render->submission, &pixels, tolerance.edge_radius,
                                judge::ValueMode::contribution};
    inputs.visible_floor = tolerance.absolute;
    if (judge::fails(judge::compare(inputs), tolerance)) return false;
  }
  verdict->status = judge::Status::ok;
  verdict->how = TermFault::chosen;
  verdict->exponent = static_cast<float>(exponent);
  verdict->scale = free_strength ? std::optional<float>(static_cast<float>(factors.front())) : std::nullopt;
  std::erase_if(judgement.findings, [](const Finding& f) {
    return f.term == spec::Term::specular && f.severity == Severity::error;
  });
  judgement.findings.push_back(judge::chosen_finding(task, *verdict));
  judgement.passed = std::none_of(judgement.terms.begin(), judgement.terms.end(),
                                  [](const judge::TermVerdict& v) { return v.status != judge::Status::ok; }) &&
                     std::none_of(judgement.findings.begin(), judgement.findings.end(),
                                  [](const Finding& f) { return f.severity == Severity::error; });
  return true;
}

}  // namespace grader::runner
