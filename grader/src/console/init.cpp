#include "console/init.h"

#include <cstdio>

namespace grader::console {

namespace {

std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f%%", share * 100);
  return text;
}

void print_guesses(const init::Guesses& g, std::ostream& out) {
  out << "Uniforms, as guessed from their names:\n";
  for (const init::UniformGuess& u : g.uniforms) {
    out << "  " << u.name << " (" << u.type << "): ";
    if (u.role) {
      out << spec::role_info(*u.role).name;
      if (spec::role_info(*u.role).per_light) out << " of light " << u.light + 1;
      out << ", " << u.why << "\n";
    } else if (u.fixed) {
      out << "set to one value in [interface.fixed], " << u.why << "\n";
    } else {
      out << "could not guess" << (u.why.empty() ? "" : ": " + u.why) << "\n";
    }
  }
  out << "Attributes:";
  for (const init::AttributeGuess& a : g.attributes) out << " " << a.name << " = " << spec::attribute_key(a.attribute);
  for (const std::string& a : g.unknown_attributes) out << " " << a << " = ?";
  out << "\n";
}

}  // namespace

Result<init::InitOutcome> init(const init::InitRequest& request, std::ostream& out) {
  Result<init::InitOutcome> outcome = init::init_task(request);
  if (!outcome) return outcome;
  const init::InitOutcome& o = *outcome;
  print_guesses(o.guesses, out);
  out << "Models tried against the reference's renders (" << o.tried.size() << "), best first:\n";
  for (std::size_t i = 0; i < o.tried.size() && i < 4; ++i) {
    const init::Candidate& c = o.tried[i];
    out << (i == 0 ? "  chosen: " : "          ") << c.label << ": ";
    if (c.disagreeing == 0) out << "agrees in all " << c.setups << " setups\n";
    else out << "differs in " << c.disagreeing << " of " << c.setups << " setups (worst " << c.worst_setup << ", "
             << percent(c.worst) << " of its pixels)\n";
  }
  if (!o.agreed)
    out << "No model agrees with the reference everywhere: the reference computes something the task file "
           "cannot declare, or a guess above is wrong. Correct the guesses in "
        << o.task_file << " and run `grader verify " << o.folder << "`.\n";
  const runner::TaskVerification& v = o.verification;
  std::size_t oracle_ok = 0;
  for (const runner::OracleRow& r : v.oracle) oracle_ok += r.ok ? 1 : 0;
  const bool reference_passes = !v.rows.empty() && v.rows.front().outcome.matches;
  out << "Wrote " << o.task_file << " with " << v.setups.size() << " setups; verify: oracle " << oracle_ok << "/"
      << v.oracle.size() << " passes agree, the reference " << (reference_passes ? "passes" : "does not pass")
      << ".\n";
  for (const std::string& hint : v.oracle_hints) out << "  hint: " << hint << "\n";
  for (const std::string& warning : v.warnings) out << "  warning: " << warning << "\n";
  if (o.verified)
    out << "Next: read the guesses in " << o.task_file << ", then `grader mutate " << o.folder
        << "` to see which mistakes its scenes catch, and add mistakes and samples (docs/init.md).\n";
  return outcome;
}

}  // namespace grader::console
