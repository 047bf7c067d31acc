// One-change mutants of a reference (mutants.h): every operator and where it applies. Long
// because it is one table of operators, each a few lines over the syntax tree of glsl_syntax.h.
#include "frontend/mutants.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <regex>
#include <optional>
#include <set>
#include <string_view>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>

#include "frontend/glsl_syntax.h"

namespace grader::frontend {
namespace {

using glsl::Expression;
using glsl::Storage;
using glsl::Token;

// A call in the text: the name's token, its parentheses and its arguments' extents.
struct Call {
  std::size_t begin = 0, end = 0;                              // from the name to past ')'
  std::vector<std::pair<std::size_t, std::size_t>> arguments;  // [begin, end) of each, trimmed
};

std::optional<Call> call_at(const std::vector<Token>& tokens, std::size_t name_index,
                            const std::string& text) {
  if (name_index + 1 >= tokens.size() || tokens[name_index + 1].text != "(") return std::nullopt;
  Call call;
  call.begin = tokens[name_index].offset;
  int depth = 0;
  std::size_t argument_start = tokens[name_index + 1].offset + 1;
  for (std::size_t t = name_index + 1; t < tokens.size(); ++t) {
    const std::string& mark = tokens[t].text;
    if (mark == "(" || mark == "[") ++depth;
    if (mark == ")" || mark == "]") --depth;
    if ((mark == "," && depth == 1) || depth == 0) {
      std::size_t b = argument_start, e = tokens[t].offset;
      while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
      while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
      call.arguments.emplace_back(b, e);
      argument_start = tokens[t].offset + 1;
    }
    if (depth == 0) {
      call.end = tokens[t].offset + 1;
      return call;
    }
  }
  return std::nullopt;
}

// Offsets of the starts of lines, for a 1-based line and column.
struct Lines {
  std::vector<std::size_t> starts{0};
  explicit Lines(const std::string& text) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') starts.push_back(i + 1);
  }
  std::pair<int, int> line_column(std::size_t offset) const {
    const auto after = std::upper_bound(starts.begin(), starts.end(), offset);
    const auto line = static_cast<std::size_t>(after - starts.begin());
    return {static_cast<int>(line), static_cast<int>(offset - starts[line - 1] + 1)};
  }
};

// The built-in functions whose calls the operators edit.
bool site_call(const Expression* e) {
  static const std::set<std::string> names = {"max", "min", "clamp", "normalize", "reflect", "pow", "dot"};
  return e->kind == Expression::Kind::call && e->callee == Expression::Callee::builtin && !e->constant &&
         names.contains(e->op);
}

// An edit of one stage's text.
struct Edit {
  MutationOperator op;
  std::size_t begin, end;
  std::string replacement;
};

// Pieces put together one after another: GCC 12 at -O3 warns falsely (-Wrestrict) on
// "literal" + std::string.
std::string cat(std::initializer_list<std::string_view> pieces) {
  std::string out;
  for (std::string_view piece : pieces) out.append(piece);
  return out;
}

bool simple(const std::string& expression) {
  return std::all_of(expression.begin(), expression.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' || c == ']';
  });
}

std::string negated(const std::string& expression) {
  if (!expression.empty() && expression[0] == '-') return expression.substr(1);
  return simple(expression) ? cat({"-", expression}) : cat({"-(", expression, ")"});
}

std::string zero_of(const glsl::Type& type) {
  if (type.scalar()) return "0.0";
  return cat({"vec", std::to_string(type.rows), "(0.0)"});
}

// Collects the edits of one stage from its syntax.
class Sites {
 public:
  Sites(const std::string& text, const glsl::Syntax& syntax, const spec::Interface& interface)
      : text_(text), syntax_(syntax), interface_(interface) {
    for (const glsl::Variable* v : syntax.global_variables())
      if (v->storage == Storage::uniform) uniform_roots_.insert(v->name);
    // In glslang's order: calls and sums as the walk meets them, then the uniforms' swaps and
    // constants (they need every uniform the stage reads).
    glsl::walk(syntax, [&](const Expression* e) {
      visit(e);
      return true;
    });
    add_uniform_edits();
  }

  std::vector<Edit> edits;

 private:
  void visit(const Expression* e) {
    if (site_call(e)) on_call(e);
    if (e->kind == Expression::Kind::binary && e->op == "+" && e->type.vector()) {
      summand(e->operands[0], e->type);
      summand(e->operands[1], e->type);
    }
    if (e->kind == Expression::Kind::assignment && e->op == "+=" && e->type.vector())
      summand(e->operands[1], e->type);
    if (e->kind == Expression::Kind::identifier && e->variable != nullptr &&
        e->variable->storage == Storage::uniform)
      uniform_uses_.push_back(e->begin);
    // The type of each access as written ("Light.Position": a vec4), for a constant of its type.
    if (e->kind == Expression::Kind::identifier || e->kind == Expression::Kind::member ||
        e->kind == Expression::Kind::index)
      access_types_[{e->begin, e->end}] = e->type.float_name();
  }

  void add_uniform_edits() {
    for (const std::size_t at : uniform_uses_) {
      const spec::UniformBinding* binding = nullptr;
      std::size_t end = at;
      // The longest access written here that the task declares: "lights[1].position", "uKd".
      for (std::size_t e = at; e <= text_.size(); ++e) {
        if (e < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[e])) || text_[e] == '_' ||
                                 text_[e] == '.' || text_[e] == '[' || text_[e] == ']'))
          continue;
        for (std::size_t cut = e; cut > at; --cut)
          if (const spec::UniformBinding* b = interface_.find_name(text_.substr(at, cut - at))) {
            binding = b;
            end = cut;
            break;
          }
        break;
      }
      if (binding == nullptr) continue;
      const spec::RoleInfo& role = spec::role_info(binding->role);
      // A constant of the type the shader declares (a vec4 light position, a float strength).
      const auto declared = access_types_.find({at, end});
      const std::string type = declared != access_types_.end() ? declared->second : "";
      if (type == "vec3" || type == "float" || type == "vec4")
        edits.push_back({MutationOperator::uniform_constant, at, end,
                         type == "vec3" ? "vec3(0.5)" : type == "vec4" ? "vec4(0.5, 0.5, 0.5, 1.0)" : "1.0"});
      for (const spec::UniformBinding& other : interface_.uniforms) {
        if (other.name == binding->name || std::string(spec::role_info(other.role).type) != role.type)
          continue;
        if (!swappable(*binding, other)) continue;
        const std::string root = other.name.substr(0, other.name.find_first_of(".["));
        if (!uniform_roots_.contains(root)) continue;  // the stage does not declare it
        edits.push_back({MutationOperator::swap_uniform, at, end, other.name});
      }
    }
  }

  // Two roles a student mixes up: coefficients or light intensities of different terms, a
  // light's position and direction, or the same role of two lights.
  static bool swappable(const spec::UniformBinding& a, const spec::UniformBinding& b) {
    const spec::RoleInfo& ra = spec::role_info(a.role);
    const spec::RoleInfo& rb = spec::role_info(b.role);
    if (a.role == b.role) return a.light != b.light;
    if (ra.term && rb.term && *ra.term != *rb.term && ra.per_light == rb.per_light &&
        a.role != spec::Role::shininess && b.role != spec::Role::shininess)
      return a.light == b.light;
    const auto placed = [](spec::Role r) {
      return r == spec::Role::light_position || r == spec::Role::light_direction ||
             r == spec::Role::spot_direction;
    };
    return placed(a.role) && placed(b.role) && a.light == b.light;
  }

  std::string piece(std::pair<std::size_t, std::size_t> extent) const {
    return text_.substr(extent.first, extent.second - extent.first);
  }

  void on_call(const Expression* e) {
    const std::optional<Call> call = call_at(syntax_.tokens(), e->token, text_);
    if (!call || call->arguments.size() != e->operands.size()) return;
    const auto& args = call->arguments;
    const std::string& name = e->op;
    if ((name == "max" || name == "min") && args.size() == 2) {
      for (std::size_t keep = 0; keep < 2; ++keep)
        if (e->operands[1 - keep]->constant) {
          const std::string kept = piece(args[keep]);
          edits.push_back({MutationOperator::drop_clamp, call->begin, call->end,
                           simple(kept) ? kept : cat({"(", kept, ")"})});
        }
    } else if (name == "clamp") {
      edits.push_back({MutationOperator::drop_clamp, call->begin, call->end, cat({"(", piece(args[0]), ")"})});
    } else if (name == "normalize") {
      edits.push_back(
          {MutationOperator::drop_normalize, call->begin, call->end, cat({"(", piece(args[0]), ")"})});
    } else if (name == "reflect" && args.size() == 2) {
      edits.push_back(
          {MutationOperator::reflect_sign, args[0].first, args[0].second, negated(piece(args[0]))});
      edits.push_back(
          {MutationOperator::negate_vector, args[1].first, args[1].second, negated(piece(args[1]))});
    } else if (name == "dot") {
      for (const auto& arg : args)
        edits.push_back({MutationOperator::negate_vector, arg.first, arg.second, negated(piece(arg))});
    } else if (name == "pow" && args.size() == 2) {
      if (!e->operands[1]->constant)
        edits.push_back({MutationOperator::replace_exponent, args[1].first, args[1].second, "1.0"});
    }
  }

  // A variable added into a vector sum: dropped, doubled, scaled. (An operand of another type
  // than the sum's is converted first, so it is no longer the variable alone.)
  void summand(const Expression* operand, const glsl::Type& sum) {
    if (operand->kind != Expression::Kind::identifier || operand->variable == nullptr || operand->constant ||
        operand->variable->block_member || operand->type.base != sum.base)
      return;
    const std::size_t at = operand->begin, end = operand->end;
    const std::string& name = operand->op;
    edits.push_back({MutationOperator::drop_summand, at, end, zero_of(operand->type)});
    edits.push_back({MutationOperator::term_twice, at, end, cat({"(2.0 * ", name, ")"})});
    for (const char* factor : {"0.9", "0.75"})
      edits.push_back({MutationOperator::scale_term, at, end, cat({"(", factor, " * ", name, ")"})});
  }

  const std::string& text_;
  const glsl::Syntax& syntax_;
  const spec::Interface& interface_;
  std::set<std::string> uniform_roots_;  // the uniforms this stage declares
  std::map<std::pair<std::size_t, std::size_t>, std::string> access_types_;  // text span -> its float type
  std::vector<std::size_t> uniform_uses_;
};

// What the vertex stage offers a computation moved into it: the plain outputs it declares, the
// uniforms it declares and where the end of its main() is.
struct VertexStage {
  std::set<std::string> outputs;
  std::set<std::string> uniforms;
  std::set<std::string> names;          // every identifier of the text
  std::optional<std::size_t> main_end;  // the offset of main()'s closing brace
};

VertexStage vertex_stage_of(const glsl::Syntax& syntax);

// The closing brace of `void main() { ... }`, unless main returns early (then code placed at
// its end would not always run).
std::optional<std::size_t> main_end(const std::vector<Token>& tokens) {
  for (std::size_t t = 0; t + 4 < tokens.size(); ++t) {
    if (tokens[t].text != "void" || tokens[t + 1].text != "main" || tokens[t + 2].text != "(") continue;
    std::size_t b = t + 3;
    while (b < tokens.size() && tokens[b].text != "{") ++b;
    int depth = 0;
    for (std::size_t e = b; e < tokens.size(); ++e) {
      if (tokens[e].text == "return") return std::nullopt;
      if (tokens[e].text == "{") ++depth;
      if (tokens[e].text == "}" && --depth == 0) return tokens[e].offset;
    }
  }
  return std::nullopt;
}

VertexStage vertex_stage_of(const glsl::Syntax& syntax) {
  VertexStage stage;
  for (const glsl::Variable* v : syntax.global_variables()) {
    if (v->storage == Storage::output && !v->builtin && !v->flat && !v->block_member &&
        v->type.base != glsl::Type::Base::block)
      stage.outputs.insert(v->name);
    if (v->storage == Storage::uniform) stage.uniforms.insert(v->name);
  }
  for (const Token& t : syntax.tokens())
    if (t.identifier()) stage.names.insert(t.text);
  stage.main_end = main_end(syntax.tokens());
  return stage;
}

// Where declarations can go that every function sees: after the #version line, and after the
// default precision statements that follow it (GLSL ES needs one before a float is declared).
std::size_t after_version(const std::string& text) {
  const std::size_t version = text.find("#version");
  if (version == std::string::npos) return 0;
  std::size_t eol = text.find('\n', version);
  std::size_t at = eol == std::string::npos ? text.size() : eol + 1;
  static const std::regex precision(R"(^\s*precision\s+\w+\s+\w+\s*;.*(\n|$))");
  for (std::size_t line = at; line < text.size();) {
    const std::size_t end = text.find('\n', line);
    const std::string content = text.substr(line, end == std::string::npos ? std::string::npos : end - line + 1);
    std::smatch m;
    if (std::regex_match(content, m, precision)) at = end == std::string::npos ? text.size() : end + 1;
    else if (content.find_first_not_of(" \t\r\n") != std::string::npos && content.find("//") != content.find_first_not_of(" \t")) break;
    line = end == std::string::npos ? text.size() : end + 1;
  }
  return at;
}

constexpr std::string_view moved_name = "grader_moved";

// A computation of the fragment stage that reads only what the vertex stage has too (its
// outputs, uniforms, constants): the outermost such call, moved into the vertex stage and
// interpolated, as a student does who computes per vertex what belongs per fragment.
struct Move {
  std::size_t begin, end;  // the call in the fragment text
  std::string type;
  std::map<std::string, std::string> uniforms;  // read, with their types
};

class MoveSites {
 public:
  MoveSites(const std::string& text, const glsl::Syntax& syntax, const VertexStage& vertex)
      : text_(text), syntax_(syntax), vertex_(vertex) {
    glsl::walk(syntax, [&](const Expression* e) { return !try_move(e); });
  }

  std::vector<Move> moves;

 private:
  struct Reads {
    bool varying = false;
    std::map<std::string, std::string> uniforms;
  };

  // Derivatives and interpolation functions, which the vertex stage does not have.
  static bool fragment_only(const std::string& name) {
    return name.starts_with("dFd") || name.starts_with("fwidth") || name.starts_with("interpolateAt");
  }

  bool readable(const Expression* e, Reads& reads) const {
    if (e->constant) return true;  // glslang holds its value
    using Kind = Expression::Kind;
    switch (e->kind) {
      case Kind::identifier: {
        const glsl::Variable* v = e->variable;
        if (v == nullptr) return false;
        if (v->storage == Storage::uniform) {
          // A member of a block without an instance name: read where the vertex stage has it.
          if (v->block_member) return vertex_.uniforms.contains(v->name);
          const std::string type = v->type.float_name();
          if (!vertex_.uniforms.contains(v->name) && (type.empty() || vertex_.names.contains(v->name))) return false;
          reads.uniforms[v->name] = type;
          return true;
        }
        if (v->storage == Storage::input && !v->builtin && !v->flat && !v->block_member &&
            v->type.base != glsl::Type::Base::block && vertex_.outputs.contains(v->name)) {
          reads.varying = true;
          return true;
        }
        return false;
      }
      case Kind::literal:
        return true;
      case Kind::member:
        return readable(e->operands[0], reads);
      case Kind::index:
      case Kind::binary:
        return readable(e->operands[0], reads) && readable(e->operands[1], reads);
      case Kind::prefix:
        return e->op != "++" && e->op != "--" && readable(e->operands[0], reads);
      case Kind::call:
        if (e->callee == Expression::Callee::function || e->callee == Expression::Callee::method ||
            (e->callee == Expression::Callee::builtin && fragment_only(e->op)))
          return false;
        for (const Expression* a : e->operands)
          if (!readable(a, reads)) return false;
        return true;
      default:  // assignments, ++ and --, ?: and the comma
        return false;
    }
  }

  bool try_move(const Expression* e) {
    if (!site_call(e)) return false;
    const std::string type = e->type.float_name();
    Reads reads;
    if (type.empty() || !readable(e, reads) || !reads.varying) return false;
    const std::optional<Call> call = call_at(syntax_.tokens(), e->token, text_);
    if (!call || call->arguments.size() != e->operands.size()) return false;
    moves.push_back({call->begin, call->end, type, reads.uniforms});
    return true;  // the outermost: nothing inside it moves alone
  }

  const std::string& text_;
  const glsl::Syntax& syntax_;
  const VertexStage& vertex_;
};

// Whether glslang compiles `text` as a stage of GLSL 3.30 core: the operators edit only texts
// it accepts.
bool compiles(const std::string& text, int stage) {
  glslang::TShader shader(stage == 0 ? EShLangVertex : EShLangFragment);
  const char* source = text.c_str();
  const int length = static_cast<int>(text.size());
  shader.setStringsWithLengths(&source, &length, 1);
  return shader.parse(GetDefaultResources(), 330, ECoreProfile, false, false, EShMsgDefault);
}

}  // namespace

const char* operator_name(MutationOperator op) {
  switch (op) {
    case MutationOperator::drop_clamp:
      return "drop_clamp";
    case MutationOperator::drop_normalize:
      return "drop_normalize";
    case MutationOperator::negate_vector:
      return "negate_vector";
    case MutationOperator::reflect_sign:
      return "reflect_sign";
    case MutationOperator::swap_uniform:
      return "swap_uniform";
    case MutationOperator::uniform_constant:
      return "uniform_constant";
    case MutationOperator::drop_summand:
      return "drop_summand";
    case MutationOperator::term_twice:
      return "term_twice";
    case MutationOperator::scale_term:
      return "scale_term";
    case MutationOperator::replace_exponent:
      return "replace_exponent";
    case MutationOperator::move_to_vertex:
      return "move_to_vertex";
  }
  return "?";
}

const std::vector<MutationOperator>& all_operators() {
  static const std::vector<MutationOperator> list = {
      MutationOperator::drop_clamp,    MutationOperator::drop_normalize,
      MutationOperator::negate_vector, MutationOperator::reflect_sign,
      MutationOperator::swap_uniform,  MutationOperator::uniform_constant,
      MutationOperator::drop_summand,  MutationOperator::term_twice,
      MutationOperator::scale_term,    MutationOperator::replace_exponent,
      MutationOperator::move_to_vertex};
  return list;
}

std::string Mutant::description() const {
  return cat({stage == 0 ? "vertex" : "fragment", " line ", std::to_string(line), ": ", before, " -> ", after,
              op == MutationOperator::move_to_vertex ? ", computed in the vertex shader" : ""});
}

std::vector<Mutant> generate_mutants(const ShaderFile& vertex, const ShaderFile& fragment,
                                     const spec::Interface& interface) {
  init_glslang();
  std::vector<Mutant> out;
  std::set<std::string> seen;
  // The texts as compiled; a move changes both, the vertex stage's as read in the first round.
  const std::string texts[2] = {without_line_directives(vertex.text), without_line_directives(fragment.text)};
  VertexStage vertex_stage;
  for (int stage = 0; stage < 2; ++stage) {
    const std::string& text = texts[stage];
    if (!compiles(text, stage)) continue;
    const std::optional<glsl::Syntax> syntax = glsl::Syntax::read(text, stage == 1);
    if (!syntax) continue;
    const Sites sites(text, *syntax, interface);
    const Lines lines(text);
    const auto add = [&](MutationOperator op, std::size_t begin, std::size_t end, const std::string& after,
                         const std::string& vertex_text, const std::string& fragment_text) {
      if (!seen.insert(vertex_text + '\0' + fragment_text).second) return;
      Mutant m;
      m.op = op;
      m.stage = stage;
      std::tie(m.line, m.column) = lines.line_column(begin);
      m.before = text.substr(begin, end - begin);
      m.after = after;
      m.vertex = vertex_text;
      m.fragment = fragment_text;
      out.push_back(std::move(m));
    };
    for (const Edit& edit : sites.edits) {
      std::string changed = text;
      changed.replace(edit.begin, edit.end - edit.begin, edit.replacement);
      if (changed == text) continue;
      add(edit.op, edit.begin, edit.end, edit.replacement, stage == 0 ? changed : vertex.text,
          stage == 1 ? changed : fragment.text);
    }
    if (stage == 0) {
      vertex_stage = vertex_stage_of(*syntax);
      continue;
    }
    // Moves into the vertex stage.
    if (!vertex_stage.main_end || vertex_stage.names.contains(std::string(moved_name)) ||
        text.find(moved_name) != std::string::npos)
      continue;
    const MoveSites moves(text, *syntax, vertex_stage);
    for (const Move& move : moves.moves) {
      const std::string expression = text.substr(move.begin, move.end - move.begin);
      std::string declarations = cat({"out ", move.type, " ", moved_name, ";\n"});
      for (const auto& [name, type] : move.uniforms)
        if (!vertex_stage.uniforms.contains(name)) declarations += cat({"uniform ", type, " ", name, ";\n"});
      std::string changed_vertex = texts[0];
      changed_vertex.insert(*vertex_stage.main_end, cat({"    ", moved_name, " = ", expression, ";\n"}));
      changed_vertex.insert(after_version(changed_vertex), declarations);
      std::string changed_fragment = text;
      changed_fragment.replace(move.begin, move.end - move.begin, moved_name);
      changed_fragment.insert(after_version(changed_fragment),
                              cat({"in ", move.type, " ", moved_name, ";\n"}));
      add(MutationOperator::move_to_vertex, move.begin, move.end, std::string(moved_name), changed_vertex,
          changed_fragment);
    }
  }
  return out;
}

}  // namespace grader::frontend
