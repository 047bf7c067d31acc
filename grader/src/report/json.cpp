#include "report/json.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>

#include <unistd.h>

#include "report/markup.h"
#include "report/score.h"

namespace grader::report {
namespace {

// JSON has no NaN or Inf: they are written as strings, so the report stays valid.
nlohmann::json number(float value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Inf" : "-Inf";
  return std::round(static_cast<double>(value) * 1e5) / 1e5;
}

nlohmann::json colour(const std::array<float, 3>& c) {
  return nlohmann::json::array({number(c[0]), number(c[1]), number(c[2])});
}

}  // namespace

nlohmann::json with_valid_utf8(nlohmann::json document) {
  if (document.is_string()) return valid_utf8(document.get_ref<const std::string&>());
  if (document.is_array()) {
    for (nlohmann::json& item : document) item = with_valid_utf8(std::move(item));
    return document;
  }
  if (document.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto& [key, value] : document.items()) out[valid_utf8(key)] = with_valid_utf8(value);
    return out;
  }
  return document;
}

std::string dump_json(const nlohmann::json& document) {
  return document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

namespace {

// A word as a POSIX shell reads it back: as it is when it is plain, else in single quotes.
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("_./-+=:,@").find(c) != std::string_view::npos;
  });
  if (plain) return word;
  // Bytes that are not valid UTF-8 (a folder named in another encoding) or are control characters
  // would not survive the report's UTF-8 or a terminal: $'...' (bash, zsh, ksh) spells them as
  // \xHH, so the command names the folder that exists, byte for byte.
  bool awkward = false;
  for (std::size_t i = 0; i < word.size();) {
    const auto byte = static_cast<unsigned char>(word[i]);
    const std::size_t length = byte < 0x80 ? 1 : utf8_sequence_length(word, i);
    if (length == 0 || byte < 0x20 || byte == 0x7F) {
      awkward = true;
      break;
    }
    i += length;
  }
  if (awkward) {
    std::string out = "$'";
    for (std::size_t i = 0; i < word.size();) {
      const auto byte = static_cast<unsigned char>(word[i]);
      const std::size_t length = byte < 0x80 ? 1 : utf8_sequence_length(word, i);
      if (length == 0 || byte < 0x20 || byte == 0x7F) {
        char code[8];
        std::snprintf(code, sizeof code, "\\x%02X", byte);
        out += code;
        ++i;
      } else {
        if (word[i] == '\'' || word[i] == '\\') out += '\\';
        out.append(word, i, length);
        i += length;
      }
    }
    return out + "'";
  }
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The scale a wrong term is scored by, as the task's [score] gives it.
nlohmann::json credit_rule(const spec::ScoreRule& rule) {
  if (rule.credit == spec::Credit::all_or_nothing) return {{"rule", "all_or_nothing"}};
  return {{"rule", "partial"}, {"widely", rule.widely}, {"far", rule.far}, {"most", rule.most}};
}

}  // namespace

std::string reproduce_command(const Report& report) {
  const std::string files = report.submission_files.size() == 2
                                ? "--vert " + shell_word(report.submission_files[0]) + " --frag " +
                                      shell_word(report.submission_files[1])
                                : shell_word(report.submission);
  return "grader check " + shell_word(report.task) + " " + files;
}

nlohmann::json to_json(const Report& report) {
  nlohmann::json out;
  out["task"] = report.task;
  out["submission"] = report.submission;
  // For disputes: which grader wrote it, and the command that grades the same files again.
  out["grader_version"] = GRADER_VERSION;
  out["reproduce"] = reproduce_command(report);
  out["task_digest"] = report.task_digest;
  out["verdict"] = verdict_name(report.verdict);
  out["score"] = std::round(report.score * 100) / 100;
  out["max_score"] = report.max_score;
  out["credit"] = credit_rule(report.score_rule);
  const std::vector<double> credits = term_credits(report);  // the share of its weight each earns
  std::size_t index = 0;
  nlohmann::json terms = nlohmann::json::object();
  for (const TermReport& term : report.terms) {
    nlohmann::json t;
    t["status"] = term_status_name(term.status);
    t["weight"] = term.weight;
    t["credit"] = credits[index++];
    if (term.status != TermStatus::untested) {
      t["scenes_judged"] = term.setups_judged;
      t["scenes_wrong"] = term.setups_wrong;
      t["fail_fraction"] = std::round(term.fail_fraction * 1e5) / 1e5;
    }
    if (term.status == TermStatus::wrong) {
      t["worst_scene"] = spec::setup_label(term.worst_scene);
      t["worst_excess"] = number(term.worst_excess);
      t["non_finite_pixels"] = term.non_finite;
    }
    t["tolerance"] = {{"absolute", number(term.tolerance)},
                      {"max_fail_fraction", number(term.max_fail_fraction)}};
    terms[spec::term_name(term.term)] = t;
  }
  out["terms"] = terms;
  nlohmann::json scenes = nlohmann::json::object();
  for (const SceneReport& scene : report.scenes) {
    nlohmann::json wrong = nlohmann::json::array();
    for (spec::Term term : scene.wrong) wrong.push_back(spec::term_name(term));
    scenes[spec::setup_label(scene.name)] = {
        {"wrong", wrong}, {"description", scene.description}, {"resolution", scene.resolution}};
  }
  out["scenes"] = scenes;
  nlohmann::json findings = nlohmann::json::array();
  for (const Finding& f : report.findings) {
    nlohmann::json j;
    j["severity"] = severity_name(f.severity);
    j["term"] = f.term ? nlohmann::json(spec::term_name(*f.term)) : nlohmann::json(nullptr);
    j["code"] = code_name(f.code);
    j["message"] = f.message;
    j["hint"] = f.hint;
    if (!f.scene.empty()) j["scene"] = spec::setup_label(f.scene);
    if (f.pixel) j["pixel"] = {(*f.pixel)[0], (*f.pixel)[1]};
    if (f.expected) j["expected"] = colour(*f.expected);
    if (f.actual) j["actual"] = colour(*f.actual);
    if (f.tolerance) j["tolerance_at_pixel"] = number(*f.tolerance);
    if (const MistakeCode* mistake = explaining_mistake(f)) {
      j["mistake"] = {{"code", mistake->code}, {"agreement", std::round(f.agreement * 1e4) / 1e4}};
      if (!f.mistake_parameter.empty())
        j["mistake"]["parameter"] = {{"name", f.mistake_parameter}, {"value", f.mistake_value}};
    }
    findings.push_back(j);
  }
  out["findings"] = findings;
  nlohmann::json diagnostics = nlohmann::json::array();
  for (const Diagnostic& d : report.diagnostics) {
    nlohmann::json j;
    j["stage"] = d.stage;
    j["file"] = d.where.file;
    j["line"] = d.where.line;
    j["column"] = d.where.column;
    j["severity"] = severity_name(d.severity);
    j["message"] = d.message;
    j["source"] = d.source;
    diagnostics.push_back(j);
  }
  out["diagnostics"] = diagnostics;
  out["renderer"] = report.renderer;
  out["resolution"] = report.resolution;
  // Everything that depends on the run rather than the submission (time, and how many renders
  // the cache saved) sits under "timing", so reports compare equal without it.
  out["timing"] = {{"seconds", std::round(report.seconds * 1e4) / 1e4}, {"renders", report.renders}};
  return with_valid_utf8(std::move(out));
}

Result<void> write_atomically(const std::string& path,
                              const std::function<Result<void>(const std::string& temporary)>& write) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target(path);
  const std::string temporary =
      (target.parent_path() /
       (target.stem().string() + ".tmp" + std::to_string(::getpid()) + target.extension().string()))
          .string();
  if (Result<void> written = write(temporary); !written) {
    fs::remove(temporary, ec);
    return written;
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(temporary, ec);
    return fail("cannot write " + path + ": " + why);
  }
  return {};
}

Result<void> write_file_atomically(const std::string& path, const std::string& text) {
  std::error_code ec;
  if (const std::filesystem::path target(path); target.has_parent_path())
    std::filesystem::create_directories(target.parent_path(), ec);
  return write_atomically(path, [&](const std::string& temporary) -> Result<void> {
    // The reason (errno: "No space left on device", "Permission denied") is what a person
    // needs to act on, so a failed open, write or close says it.
    auto failed = [&] { return fail("cannot write " + path + ": " + std::strerror(errno ? errno : EIO)); };
    errno = 0;
    std::FILE* out = std::fopen(temporary.c_str(), "wb");
    if (out == nullptr) return failed();
    const bool written =
        std::fwrite(text.data(), 1, text.size(), out) == text.size() && std::fflush(out) == 0;
    const int write_errno = errno;
    if (std::fclose(out) != 0 || !written) {
      if (!written) errno = write_errno;
      return failed();
    }
    return {};
  });
}

}  // namespace grader::report
