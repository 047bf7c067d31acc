// The words of the reports: every typed value the judge hands on (a term's status, a finding's
// code) is spelled here and nowhere else. What a report says is stable across versions
// (docs/report.md section 4), so a name here never changes.
#pragma once

#include <optional>
#include <string>

#include "grader/finding.h"
#include "grader/grader.h"  // verdict_name, defined in names.cpp

namespace grader::report {

// A verdict as verdict_name spells it, read back (an expect.toml); none for another word.
std::optional<Verdict> parse_verdict(const std::string& name);
// "pass, fail, compile_error, ...": every verdict, for a message that lists them.
std::string verdict_names();

// "ok", "wrong", "untested": a term's status as every report spells it.
const char* term_status_name(TermStatus status);
// "negative", "hidden_negative", ...: the second half of a term's finding code.
const char* fault_name(TermFault fault);
// "light.uncontrolled", "interface.no_position", ...
const char* rule_name(Rule rule);
// "diffuse.negative", "combined.wrong", or a library mistake's own code.
std::string code_name(const FindingCode& code);
// A code as code_name spells it, read back (a written report): a term's fault or a rule where
// the words are one, else a library mistake's code. code_name(parse_code(s)) == s.
FindingCode parse_code(const std::string& name);
// A finding's code in one sentence for people ("The diffuse light goes below zero."), for the
// class index and anywhere a code stands alone: every term fault and every rule has one. A
// library mistake's code ("diffuse.not_clamped") has none here: its task's mistake.toml holds
// its message, so it is empty.
std::string code_sentence(const FindingCode& code);

// A setup as spec::setup_label spells it ("sphere/key"), read back (a written report); none
// for words without a scene and a light.
std::optional<spec::SetupName> parse_setup_label(const std::string& label);

// Where a diagnostic points, as editors read it: "file:line:column" (line and column when
// known), with `file` for its file.
std::string diagnostic_place(const Diagnostic& d, const std::string& file);

}  // namespace grader::report
