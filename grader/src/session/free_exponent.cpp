#include "session/free_exponent.h"

#include <algorithm>
#include <cmath>

#include "judge/rules.h"

namespace grader::runner {

bool fit_free_exponent(const spec::Task& task, RenderStore& store, const std::vector<judge::SetupRenders>& renders,
                       judge::Judgement& judgement) {
  if (!task.interface.is_free(spec::Role::shininess)) return false;
  auto verdict = std::find_if(judgement.terms.begin(), judgement.terms.end(),
                              [](const judge::TermVerdict& v) { return v.term == spec::Term::specular; });
  if (verdict == judgement.terms.end() || verdict->status != judge::Status::wrong ||
      verdict->how == TermFault::nan || verdict->how == TermFault::negative)
    return false;
  const bool free_strength = task.interface.is_free(spec::Role::ks);
  // The submission's highlight in each setup (its specular render, as judged).
  std::vector<std::pair<std::size_t, const judge::PassRender*>> parts;
  for (std::size_t s = 0; s < renders.size(); ++s)
    if (const judge::PassRender* render = renders[s].find("specular")) parts.emplace_back(s, render);
  if (parts.empty()) return false;
  // At exponent `p`: the oracle's highlight in each setup, the factor that brings it closest to the
  // submission's (1 unless ks is free too), and the squared error left over every setup.
  struct Candidate {
    std::vector<Image> highlights;
    std::vector<double> factors;
    double error = 0;
  };
  auto candidate = [&](double p) {
    Candidate out;
    for (const auto& [s, render] : parts) {
      Image highlight = store.oracle_term(s, spec::Term::specular, static_cast<float>(p));
      const judge::LeastSquares fit = judge::least_squares(highlight, render->submission);
      const double k = free_strength && fit.rr > 0 ? std::max(fit.factor(), 0.0) : 1.0;
      out.error += fit.residual(k);
      out.factors.push_back(k);
      out.highlights.push_back(std::move(highlight));
    }
    return out;
  };
  auto error_at = [&](double log_p) { return candidate(std::exp(log_p)).error; };
  // A coarse search over exponents 1 to 1024 (a ratio of 1.5 apart), then golden sections on
  // the logarithm around the best, one new error per section.
  double best = 1, best_error = INFINITY;
  for (double p = 1; p <= 1024; p *= 1.5)
    if (const double e = candidate(p).error; e < best_error) best = p, best_error = e;
  const double golden = (std::sqrt(5.0) - 1) / 2;
  double low = std::log(best / 1.5), high = std::log(best * 1.5);
  double a = high - golden * (high - low), b = low + golden * (high - low);
  double error_a = error_at(a), error_b = error_at(b);
  for (int step = 0; step < 10; ++step) {
    if (error_a < error_b) {
      high = b, b = a, error_b = error_a;
      a = high - golden * (high - low), error_a = error_at(a);
    } else {
      low = a, a = b, error_a = error_b;
      b = low + golden * (high - low), error_b = error_at(b);
    }
  }
  const double exponent = std::exp((low + high) / 2);
  const Candidate fit = candidate(exponent);
  // One strength everywhere, within 5%; the fitted highlight within tolerance in every setup.
  const auto [least, most] = std::minmax_element(fit.factors.begin(), fit.factors.end());
  if (*most > *least * 1.05 + 1e-6) return false;
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (!judge::matches_scaled(task, spec::Term::specular, fit.highlights[i], static_cast<float>(fit.factors[i]),
                               parts[i].second->submission, parts[i].second->sensitivity))
      return false;
  verdict->status = judge::Status::ok;
  verdict->how = TermFault::chosen;
  verdict->exponent = static_cast<float>(exponent);
  verdict->scale = free_strength ? std::optional<float>(static_cast<float>(fit.factors.front())) : std::nullopt;
  std::erase_if(judgement.findings, [](const Finding& f) {
    return f.term == spec::Term::specular && f.severity == Severity::error;
  });
  judgement.findings.push_back(judge::chosen_finding(task, *verdict));
  judgement.passed = judge::passes(judgement);
  return true;
}

}  // namespace grader::runner
