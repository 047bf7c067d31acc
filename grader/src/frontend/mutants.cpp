#include "frontend/mutants.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <set>
#include <string_view>

#include <glslang/Include/intermediate.h>
#include <glslang/MachineIndependent/localintermediate.h>
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>

namespace grader::frontend {
namespace {

// A mark of the source text: an identifier, a number or one punctuation character. Comments
// and preprocessor lines are left out.
struct Token {
  std::string text;
  std::size_t offset = 0;
  bool identifier = false;
};

std::vector<Token> tokenize(const std::string& s) {
  std::vector<Token> out;
  std::size_t i = 0;
  bool line_start = true;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      line_start = true;
      ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (line_start && c == '#') {  // a preprocessor line
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      const std::size_t end = s.find("*/", i + 2);
      i = end == std::string::npos ? s.size() : end + 2;
      continue;
    }
    const std::size_t start = i;
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
      out.push_back({s.substr(start, i - start), start, true});
    } else if (std::isdigit(static_cast<unsigned char>(c)) ||
               (c == '.' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
      while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '.')) ++i;
      out.push_back({s.substr(start, i - start), start, false});
    } else {
      out.push_back({std::string(1, c), start, false});
      ++i;
    }
  }
  return out;
}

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

// The call of `name` in the text whose parentheses hold `inside`, the innermost.
std::optional<Call> innermost_call(const std::vector<Token>& tokens, const std::string& text,
                                   const char* name, std::size_t inside) {
  std::optional<Call> best;
  for (std::size_t t = 0; t < tokens.size(); ++t) {
    if (!tokens[t].identifier || tokens[t].text != name || tokens[t].offset > inside) continue;
    std::optional<Call> call = call_at(tokens, t, text);
    if (call && call->begin < inside && inside < call->end && (!best || call->begin > best->begin))
      best = call;
  }
  return best;
}

// Offsets of the starts of lines, for glslang's 1-based line and column.
struct Lines {
  std::vector<std::size_t> starts{0};
  explicit Lines(const std::string& text) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') starts.push_back(i + 1);
  }
  std::optional<std::size_t> offset(const glslang::TSourceLoc& loc) const {
    if (loc.line < 1 || loc.column < 1 || static_cast<std::size_t>(loc.line) > starts.size())
      return std::nullopt;
    return starts[static_cast<std::size_t>(loc.line - 1)] + static_cast<std::size_t>(loc.column - 1);
  }
  std::pair<int, int> line_column(std::size_t offset) const {
    const auto after = std::upper_bound(starts.begin(), starts.end(), offset);
    const auto line = static_cast<std::size_t>(after - starts.begin());
    return {static_cast<int>(line), static_cast<int>(offset - starts[line - 1] + 1)};
  }
};

// The location of a subtree's first leaf (a symbol or a constant): glslang places calls and
// operators elsewhere, but leaves where they are written.
std::optional<glslang::TSourceLoc> first_leaf(TIntermNode* node) {
  if (node == nullptr) return std::nullopt;
  if (node->getAsSymbolNode() || node->getAsConstantUnion()) return node->getLoc();
  if (auto* b = node->getAsBinaryNode()) return first_leaf(b->getLeft());
  if (auto* u = node->getAsUnaryNode()) return first_leaf(u->getOperand());
  if (auto* a = node->getAsAggregate())
    for (TIntermNode* child : a->getSequence())
      if (auto found = first_leaf(child)) return found;
  if (auto* s = node->getAsSelectionNode()) return first_leaf(s->getCondition());
  return std::nullopt;
}

const char* call_name(glslang::TOperator op) {
  switch (op) {
    case glslang::EOpMax:
      return "max";
    case glslang::EOpMin:
      return "min";
    case glslang::EOpClamp:
      return "clamp";
    case glslang::EOpNormalize:
      return "normalize";
    case glslang::EOpReflect:
      return "reflect";
    case glslang::EOpPow:
      return "pow";
    case glslang::EOpDot:
      return "dot";
    default:
      return nullptr;
  }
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

std::string zero_of(const glslang::TType& type) {
  if (type.isScalar()) return "0.0";
  return cat({"vec", std::to_string(type.getVectorSize()), "(0.0)"});
}

// Collects the edits of one stage from its tree.
class Sites : public glslang::TIntermTraverser {
 public:
  Sites(const std::string& text, const spec::Interface& interface)
      : text_(text), tokens_(tokenize(text)), lines_(text), interface_(interface) {}

  std::vector<Edit> edits;
  std::set<std::string> uniform_roots;  // the uniforms this stage declares and reads

  bool visitAggregate(glslang::TVisit visit, glslang::TIntermAggregate* node) override {
    if (visit == glslang::EvPreVisit) on_call(node->getOp(), node->getSequence());
    return true;
  }
  bool visitUnary(glslang::TVisit visit, glslang::TIntermUnary* node) override {
    if (visit == glslang::EvPreVisit) {
      glslang::TIntermSequence operand;
      operand.push_back(node->getOperand());
      on_call(node->getOp(), operand);
    }
    return true;
  }
  bool visitBinary(glslang::TVisit visit, glslang::TIntermBinary* node) override {
    if (visit != glslang::EvPreVisit) return true;
    const glslang::TOperator op = node->getOp();
    if ((op == glslang::EOpAdd || op == glslang::EOpAddAssign) && node->getType().isVector()) {
      if (op == glslang::EOpAdd) summand(node->getLeft());
      summand(node->getRight());
    }
    return true;
  }
  void visitSymbol(glslang::TIntermSymbol* node) override {
    if (node->getQualifier().storage != glslang::EvqUniform) return;
    uniform_roots.insert(std::string(node->getName().c_str()));
    uniform_uses_.push_back(node);
  }

  // Swaps and constants need every uniform this stage reads, so they come after the walk.
  void add_uniform_edits() {
    for (glslang::TIntermSymbol* symbol : uniform_uses_) {
      const std::optional<std::size_t> at = lines_.offset(symbol->getLoc());
      if (!at) continue;
      const spec::UniformBinding* binding = nullptr;
      std::size_t end = *at;
      // The longest access written here that the task declares: "lights[1].position", "uKd".
      for (std::size_t e = *at; e <= text_.size(); ++e) {
        if (e < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[e])) || text_[e] == '_' ||
                                 text_[e] == '.' || text_[e] == '[' || text_[e] == ']'))
          continue;
        for (std::size_t cut = e; cut > *at; --cut)
          if (const spec::UniformBinding* b = interface_.find_name(text_.substr(*at, cut - *at))) {
            binding = b;
            end = cut;
            break;
          }
        break;
      }
      if (binding == nullptr) continue;
      const spec::RoleInfo& role = spec::role_info(binding->role);
      if (std::string(role.type) == "vec3" || std::string(role.type) == "float")
        edits.push_back({MutationOperator::uniform_constant, *at, end,
                         std::string(role.type) == "vec3" ? "vec3(0.5)" : "1.0"});
      for (const spec::UniformBinding& other : interface_.uniforms) {
        if (other.name == binding->name || std::string(spec::role_info(other.role).type) != role.type)
          continue;
        if (!swappable(*binding, other)) continue;
        const std::string root = other.name.substr(0, other.name.find_first_of(".["));
        if (!uniform_roots.contains(root)) continue;  // the stage does not declare it
        edits.push_back({MutationOperator::swap_uniform, *at, end, other.name});
      }
    }
  }

 private:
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

  void on_call(glslang::TOperator op, const glslang::TIntermSequence& arguments) {
    const char* name = call_name(op);
    if (name == nullptr || arguments.empty()) return;
    const std::optional<glslang::TSourceLoc> leaf = first_leaf(arguments.front());
    const std::optional<std::size_t> at = leaf ? lines_.offset(*leaf) : std::nullopt;
    if (!at) return;
    const std::optional<Call> call = innermost_call(tokens_, text_, name, *at);
    if (!call || call->arguments.size() != arguments.size()) return;
    const auto& args = call->arguments;
    switch (op) {
      case glslang::EOpMax:
      case glslang::EOpMin:
        for (std::size_t keep = 0; keep < 2; ++keep)
          if (arguments[1 - keep]->getAsConstantUnion()) {
            const std::string kept = piece(args[keep]);
            edits.push_back({MutationOperator::drop_clamp, call->begin, call->end,
                             simple(kept) ? kept : cat({"(", kept, ")"})});
          }
        break;
      case glslang::EOpClamp:
        edits.push_back(
            {MutationOperator::drop_clamp, call->begin, call->end, cat({"(", piece(args[0]), ")"})});
        break;
      case glslang::EOpNormalize:
        edits.push_back(
            {MutationOperator::drop_normalize, call->begin, call->end, cat({"(", piece(args[0]), ")"})});
        break;
      case glslang::EOpReflect:
        edits.push_back(
            {MutationOperator::reflect_sign, args[0].first, args[0].second, negated(piece(args[0]))});
        edits.push_back(
            {MutationOperator::negate_vector, args[1].first, args[1].second, negated(piece(args[1]))});
        break;
      case glslang::EOpDot:
        for (const auto& arg : args)
          edits.push_back({MutationOperator::negate_vector, arg.first, arg.second, negated(piece(arg))});
        break;
      case glslang::EOpPow:
        if (!arguments[1]->getAsConstantUnion())
          edits.push_back({MutationOperator::replace_exponent, args[1].first, args[1].second, "1.0"});
        break;
      default:
        break;
    }
  }

  // A symbol added into a vector sum: dropped, doubled, scaled.
  void summand(TIntermNode* operand) {
    glslang::TIntermSymbol* symbol = operand->getAsSymbolNode();
    if (symbol == nullptr) return;
    const std::optional<std::size_t> at = lines_.offset(symbol->getLoc());
    const std::string name = symbol->getName().c_str();
    if (!at || text_.compare(*at, name.size(), name) != 0) return;
    const std::size_t end = *at + name.size();
    edits.push_back({MutationOperator::drop_summand, *at, end, zero_of(symbol->getType())});
    edits.push_back({MutationOperator::term_twice, *at, end, cat({"(2.0 * ", name, ")"})});
    for (const char* factor : {"0.9", "0.75"})
      edits.push_back({MutationOperator::scale_term, *at, end, cat({"(", factor, " * ", name, ")"})});
  }

  const std::string& text_;
  std::vector<Token> tokens_;
  Lines lines_;
  const spec::Interface& interface_;
  std::vector<glslang::TIntermSymbol*> uniform_uses_;
};

// The GLSL name of a float scalar, vector or matrix type; empty for any other.
std::string glsl_type(const glslang::TType& type) {
  if (type.getBasicType() != glslang::EbtFloat || type.isArray() || type.isStruct()) return "";
  if (type.isScalar()) return "float";
  if (type.isVector()) return cat({"vec", std::to_string(type.getVectorSize())});
  if (type.isMatrix()) {
    const std::string c = std::to_string(type.getMatrixCols()), r = std::to_string(type.getMatrixRows());
    return c == r ? cat({"mat", c}) : cat({"mat", c, "x", r});
  }
  return "";
}

// What the vertex stage offers a computation moved into it: the plain outputs it writes, the
// uniforms it reads and where the end of its main() is.
struct VertexStage {
  std::set<std::string> outputs;
  std::set<std::string> uniforms;       // read in the tree
  std::set<std::string> names;          // every identifier of the text
  std::optional<std::size_t> main_end;  // the offset of main()'s closing brace
};

class VertexOutputs : public glslang::TIntermTraverser {
 public:
  explicit VertexOutputs(VertexStage& stage) : stage_(stage) {}
  void visitSymbol(glslang::TIntermSymbol* node) override {
    const glslang::TQualifier& q = node->getQualifier();
    if (q.storage == glslang::EvqVaryingOut && q.builtIn == glslang::EbvNone && !q.flat &&
        node->getType().getBasicType() != glslang::EbtBlock)
      stage_.outputs.insert(node->getName().c_str());
    if (q.storage == glslang::EvqUniform) stage_.uniforms.insert(node->getName().c_str());
  }

 private:
  VertexStage& stage_;
};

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

// Where declarations can go that every function sees: after the #version line.
std::size_t after_version(const std::string& text) {
  const std::size_t version = text.find("#version");
  if (version == std::string::npos) return 0;
  const std::size_t eol = text.find('\n', version);
  return eol == std::string::npos ? text.size() : eol + 1;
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

class MoveSites : public glslang::TIntermTraverser {
 public:
  MoveSites(const std::string& text, const VertexStage& vertex)
      : text_(text), tokens_(tokenize(text)), lines_(text), vertex_(vertex) {}

  std::vector<Move> moves;

  bool visitAggregate(glslang::TVisit visit, glslang::TIntermAggregate* node) override {
    return visit != glslang::EvPreVisit || !try_move(node, node->getOp(), node->getSequence());
  }
  bool visitUnary(glslang::TVisit visit, glslang::TIntermUnary* node) override {
    glslang::TIntermSequence operand;
    operand.push_back(node->getOperand());
    return visit != glslang::EvPreVisit || !try_move(node, node->getOp(), operand);
  }

 private:
  struct Reads {
    bool varying = false;
    std::map<std::string, std::string> uniforms;
  };

  // Derivatives and interpolation functions, which the vertex stage does not have.
  static bool fragment_only(glslang::TOperator op) {
    return op >= glslang::EOpDPdx && op <= glslang::EOpInterpolateAtVertex;
  }

  bool readable(TIntermNode* node, Reads& reads) const {
    if (auto* s = node->getAsSymbolNode()) {
      const glslang::TQualifier& q = s->getQualifier();
      const std::string name = s->getName().c_str();
      if (q.storage == glslang::EvqUniform) {
        const std::string type = glsl_type(s->getType());
        if (!vertex_.uniforms.contains(name) && (type.empty() || vertex_.names.contains(name))) return false;
        reads.uniforms[name] = type;
        return true;
      }
      if (q.storage == glslang::EvqVaryingIn && q.builtIn == glslang::EbvNone && !q.flat &&
          vertex_.outputs.contains(name)) {
        reads.varying = true;
        return true;
      }
      return false;
    }
    if (node->getAsConstantUnion()) return true;
    if (auto* b = node->getAsBinaryNode()) {
      if (b->modifiesState()) return false;
      if (b->getOp() == glslang::EOpVectorSwizzle) return readable(b->getLeft(), reads);
      return readable(b->getLeft(), reads) && readable(b->getRight(), reads);
    }
    if (auto* u = node->getAsUnaryNode())
      return !u->modifiesState() && !fragment_only(u->getOp()) && readable(u->getOperand(), reads);
    if (auto* a = node->getAsAggregate()) {
      const glslang::TOperator op = a->getOp();
      if (op == glslang::EOpFunctionCall || op == glslang::EOpSequence || op == glslang::EOpNull ||
          op == glslang::EOpComma || fragment_only(op))
        return false;
      for (TIntermNode* child : a->getSequence())
        if (!readable(child, reads)) return false;
      return true;
    }
    return false;
  }

  bool try_move(glslang::TIntermTyped* node, glslang::TOperator op,
                const glslang::TIntermSequence& arguments) {
    const char* name = call_name(op);
    if (name == nullptr || arguments.empty()) return false;
    const std::string type = glsl_type(node->getType());
    Reads reads;
    if (type.empty() || !readable(node, reads) || !reads.varying) return false;
    const std::optional<glslang::TSourceLoc> leaf = first_leaf(arguments.front());
    const std::optional<std::size_t> at = leaf ? lines_.offset(*leaf) : std::nullopt;
    if (!at) return false;
    const std::optional<Call> best = innermost_call(tokens_, text_, name, *at);
    if (!best || best->arguments.size() != arguments.size()) return false;
    moves.push_back({best->begin, best->end, type, reads.uniforms});
    return true;  // the outermost: nothing inside it moves alone
  }

  const std::string& text_;
  std::vector<Token> tokens_;
  Lines lines_;
  const VertexStage& vertex_;
};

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
  // The texts as parsed; a move changes both, the vertex stage's as parsed in the first round.
  const std::string texts[2] = {without_line_directives(vertex.text), without_line_directives(fragment.text)};
  VertexStage vertex_stage;
  for (int stage = 0; stage < 2; ++stage) {
    const std::string& text = texts[stage];
    glslang::TShader shader(stage == 0 ? EShLangVertex : EShLangFragment);
    const char* source = text.c_str();
    const int length = static_cast<int>(text.size());
    shader.setStringsWithLengths(&source, &length, 1);
    if (!shader.parse(GetDefaultResources(), 330, ECoreProfile, false, false, EShMsgDefault)) continue;
    TIntermNode* root = shader.getIntermediate()->getTreeRoot();
    if (root == nullptr) continue;
    Sites sites(text, interface);
    root->traverse(&sites);
    sites.add_uniform_edits();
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
      VertexOutputs outputs(vertex_stage);
      root->traverse(&outputs);
      const std::vector<Token> tokens = tokenize(text);
      for (const Token& t : tokens)
        if (t.identifier) vertex_stage.names.insert(t.text);
      vertex_stage.main_end = main_end(tokens);
      continue;
    }
    // Moves into the vertex stage.
    if (!vertex_stage.main_end || vertex_stage.names.contains(std::string(moved_name)) ||
        text.find(moved_name) != std::string::npos)
      continue;
    MoveSites moves(text, vertex_stage);
    root->traverse(&moves);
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
