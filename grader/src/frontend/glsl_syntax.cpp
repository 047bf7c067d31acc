// A reader of GLSL's syntax with places and types (glsl_syntax.h): tokens, declarations,
// expressions and statements, enough for the interface check and the mutants. Long because it is
// one recursive-descent reader, a function a rule of the grammar.
#include "frontend/glsl_syntax.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <set>
#include <string_view>

namespace grader::frontend::glsl {
namespace {

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// Longest first, so that "<<=" is one mark.
constexpr std::array<std::string_view, 22> kMarks = {"<<=", ">>=", "++", "--", "<<", ">>", "<=", ">=", "==", "!=",
                                                     "&&", "||", "^^", "+=", "-=", "*=", "/=", "%=", "&=", "|=",
                                                     "^=", "::"};

}  // namespace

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
      // A comment's end of line still ends the line for a preprocessor line after it.
      i = end == std::string::npos ? s.size() : end + 2;
      continue;
    }
    const std::size_t start = i;
    if (is_ident_start(c)) {
      while (i < s.size() && is_ident_char(s[i])) ++i;
      out.push_back({s.substr(start, i - start), start, Token::Kind::identifier});
      continue;
    }
    if (is_digit(c) || (c == '.' && i + 1 < s.size() && is_digit(s[i + 1]))) {
      if (c == '0' && i + 1 < s.size() && (s[i + 1] == 'x' || s[i + 1] == 'X')) {
        i += 2;
        while (i < s.size() && std::isxdigit(static_cast<unsigned char>(s[i]))) ++i;
      } else {
        while (i < s.size() && (is_digit(s[i]) || s[i] == '.')) ++i;
        if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
          std::size_t j = i + 1;
          if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
          if (j < s.size() && is_digit(s[j])) {
            i = j;
            while (i < s.size() && is_digit(s[i])) ++i;
          }
        }
      }
      while (i < s.size() && is_ident_char(s[i])) ++i;  // suffixes: f, u, lf
      out.push_back({s.substr(start, i - start), start, Token::Kind::number});
      continue;
    }
    std::string_view rest(s.data() + i, s.size() - i);
    std::size_t length = 1;
    for (std::string_view mark : kMarks)
      if (rest.starts_with(mark)) {
        length = mark.size();
        break;
      }
    out.push_back({s.substr(start, length), start, Token::Kind::mark});
    i += length;
  }
  return out;
}

bool Type::numeric() const {
  return !array && (base == Base::float_type || base == Base::double_type || base == Base::int_type ||
                    base == Base::uint_type);
}

std::string Type::float_name() const {
  if (base != Base::float_type || array) return "";
  if (columns > 0)
    return columns == rows ? "mat" + std::to_string(columns)
                           : "mat" + std::to_string(columns) + "x" + std::to_string(rows);
  return rows == 1 ? "float" : "vec" + std::to_string(rows);
}

Syntax::Syntax() = default;
Syntax::Syntax(Syntax&&) noexcept = default;
Syntax& Syntax::operator=(Syntax&&) noexcept = default;
Syntax::~Syntax() = default;

namespace {

struct Unreadable {};  // thrown where the text holds what the reader does not read

using Base = Type::Base;

Type make(Base base, int rows = 1, int columns = 0) {
  Type t;
  t.base = base;
  t.rows = rows;
  t.columns = columns;
  return t;
}

// A built-in type's name: float, vec3, ivec2, mat4, mat2x3, dmat3, sampler2D, ...
std::optional<Type> builtin_type(const std::string& name) {
  if (name == "void") return make(Base::void_type);
  if (name == "float") return make(Base::float_type);
  if (name == "double") return make(Base::double_type);
  if (name == "int") return make(Base::int_type);
  if (name == "uint") return make(Base::uint_type);
  if (name == "bool") return make(Base::bool_type);
  if (name.starts_with("sampler") || name.starts_with("isampler") || name.starts_with("usampler"))
    return make(Base::sampler);
  const auto digit = [](char c) { return c >= '2' && c <= '4'; };
  struct Prefix {
    const char* text;
    Base base;
  };
  for (const Prefix& p : {Prefix{"vec", Base::float_type}, Prefix{"dvec", Base::double_type},
                          Prefix{"ivec", Base::int_type}, Prefix{"uvec", Base::uint_type},
                          Prefix{"bvec", Base::bool_type}}) {
    const std::size_t n = std::char_traits<char>::length(p.text);
    if (name.size() == n + 1 && name.starts_with(p.text) && digit(name[n])) return make(p.base, name[n] - '0');
  }
  for (const Prefix& p : {Prefix{"mat", Base::float_type}, Prefix{"dmat", Base::double_type}}) {
    const std::size_t n = std::char_traits<char>::length(p.text);
    if (!name.starts_with(p.text)) continue;
    if (name.size() == n + 1 && digit(name[n])) return make(p.base, name[n] - '0', name[n] - '0');
    if (name.size() == n + 3 && digit(name[n]) && name[n + 1] == 'x' && digit(name[n + 2]))
      return make(p.base, name[n + 2] - '0', name[n] - '0');
  }
  return std::nullopt;
}

bool is_qualifier(const std::string& w) {
  static const std::set<std::string> words = {
      "const",   "in",        "out",     "inout",    "uniform",  "attribute", "varying",  "centroid",
      "flat",    "smooth",    "noperspective", "invariant", "highp", "mediump", "lowp",     "precise",
      "layout",  "patch",     "sample",  "buffer",   "shared",   "coherent",  "volatile", "restrict",
      "readonly", "writeonly", "subroutine"};
  return words.contains(w);
}

// Built-in functions that glslang never folds, whatever their arguments.
bool never_folded(const std::string& name) {
  return name.starts_with("texture") || name.starts_with("texel") || name.starts_with("dFd") ||
         name.starts_with("fwidth") || name.starts_with("interpolateAt") || name.starts_with("noise");
}

// The type a built-in function returns, from its arguments' types; unknown where not modelled.
Type builtin_result(const std::string& name, const std::vector<Expression*>& args) {
  static const std::set<std::string> widest = {
      "radians", "degrees", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh",
      "acosh", "atanh", "pow", "exp", "log", "exp2", "log2", "sqrt", "inversesqrt", "abs", "sign", "floor",
      "trunc", "round", "roundEven", "ceil", "fract", "mod", "min", "max", "clamp", "mix", "step",
      "smoothstep", "normalize", "faceforward", "reflect", "refract", "dFdx", "dFdy", "fwidth", "dFdxFine",
      "dFdyFine", "dFdxCoarse", "dFdyCoarse", "fwidthFine", "fwidthCoarse", "interpolateAtCentroid",
      "interpolateAtSample", "interpolateAtOffset", "inverse", "matrixCompMult"};
  for (const Expression* a : args)
    if (!a->type.known()) return {};
  if (args.empty()) return {};
  const Type& first = args.front()->type;
  if (widest.contains(name)) {
    Type best = first;
    for (const Expression* a : args)
      if (a->type.columns == 0 && best.columns == 0 && a->type.rows > best.rows) best = a->type;
    return best;
  }
  if (name == "length" || name == "distance" || name == "dot" || name == "determinant")
    return make(first.base == Base::double_type ? Base::double_type : Base::float_type);
  if (name == "cross") return make(first.base, 3);
  if (name == "transpose" && first.matrix()) return make(first.base, first.columns, first.rows);
  if (name == "outerProduct" && args.size() == 2)
    return make(first.base, first.rows, args[1]->type.rows);
  if (name == "lessThan" || name == "lessThanEqual" || name == "greaterThan" || name == "greaterThanEqual" ||
      name == "equal" || name == "notEqual" || name == "not" || name == "isnan" || name == "isinf")
    return make(Base::bool_type, first.rows);
  if (name == "any" || name == "all") return make(Base::bool_type);
  if (name == "floatBitsToInt") return make(Base::int_type, first.rows);
  if (name == "floatBitsToUint") return make(Base::uint_type, first.rows);
  if (name == "intBitsToFloat" || name == "uintBitsToFloat") return make(Base::float_type, first.rows);
  if (name.starts_with("texture") && name != "textureSize" && name != "textureQueryLod")
    return make(Base::float_type, 4);
  if (name == "texelFetch" || name == "texelFetchOffset") return make(Base::float_type, 4);
  return {};
}

// The usual arithmetic conversions: the wider of two scalar kinds.
Base promoted(Base a, Base b) {
  if (a == b) return a;
  if (a == Base::double_type || b == Base::double_type) return Base::double_type;
  if (a == Base::float_type || b == Base::float_type) return Base::float_type;
  if (a == Base::uint_type || b == Base::uint_type) return Base::uint_type;
  return a;
}

Type arithmetic(const std::string& op, const Type& l, const Type& r) {
  if (!l.numeric() || !r.numeric()) return {};
  const Base base = promoted(l.base, r.base);
  if (l.matrix() && r.matrix()) return op == "*" ? make(base, l.rows, r.columns) : make(base, l.rows, l.columns);
  if (l.matrix() && r.vector()) return op == "*" ? make(base, l.rows) : Type{};
  if (l.vector() && r.matrix()) return op == "*" ? make(base, r.columns) : Type{};
  if (l.matrix()) return make(base, l.rows, l.columns);
  if (r.matrix()) return make(base, r.rows, r.columns);
  if (l.vector()) return make(base, l.rows);
  if (r.vector()) return make(base, r.rows);
  return make(base);
}

}  // namespace

class Parser {
 public:
  Parser(const std::string& text, bool fragment) : fragment_(fragment) {
    syntax_.tokens_ = tokenize(text);
    scopes_.emplace_back();
    declare_builtins(fragment);
    scopes_.emplace_back();  // the shader's own globals, above the built-in ones
  }

  std::optional<Syntax> run() {
    try {
      while (!at_end()) external_declaration();
    } catch (const Unreadable&) {
      return std::nullopt;
    }
    return std::move(syntax_);
  }

 private:
  struct Qualifiers {
    bool constant = false, flat = false, any = false;
    std::optional<Storage> storage;
    int location = -1;
  };
  struct Field {
    std::string name;
    Type type;
  };

  // --- tokens ---
  const std::vector<Token>& tokens() const { return syntax_.tokens_; }
  bool at_end() const { return pos_ >= tokens().size(); }
  const Token& peek(std::size_t ahead = 0) const {
    static const Token none{};
    return pos_ + ahead < tokens().size() ? tokens()[pos_ + ahead] : none;
  }
  bool is(const char* text, std::size_t ahead = 0) const {
    return pos_ + ahead < tokens().size() && tokens()[pos_ + ahead].text == text &&
           tokens()[pos_ + ahead].kind != Token::Kind::number;
  }
  bool accept(const char* text) {
    if (!is(text)) return false;
    ++pos_;
    return true;
  }
  const Token& expect(const char* text) {
    if (!is(text)) throw Unreadable{};
    return tokens()[pos_++];
  }
  const Token& expect_identifier() {
    if (at_end() || !peek().identifier()) throw Unreadable{};
    return tokens()[pos_++];
  }
  std::size_t end_of_previous() const {
    const Token& t = tokens()[pos_ - 1];
    return t.offset + t.text.size();
  }

  // --- nodes ---
  Expression* node(Expression::Kind kind, std::size_t begin) {
    syntax_.expressions_.push_back(std::make_unique<Expression>());
    Expression* e = syntax_.expressions_.back().get();
    e->kind = kind;
    e->begin = begin;
    return e;
  }
  Statement* statement(Statement::Kind kind) {
    syntax_.statements_.push_back(std::make_unique<Statement>());
    Statement* s = syntax_.statements_.back().get();
    s->kind = kind;
    return s;
  }
  Variable* declare(Variable v) {
    syntax_.variables_.push_back(std::make_unique<Variable>(std::move(v)));
    Variable* var = syntax_.variables_.back().get();
    scopes_.back()[var->name] = var;
    if (scopes_.size() == 2) syntax_.global_variables_.push_back(var);
    return var;
  }
  const Variable* lookup(const std::string& name) const {
    for (auto scope = scopes_.rbegin(); scope != scopes_.rend(); ++scope)
      if (auto found = scope->find(name); found != scope->end()) return found->second;
    return nullptr;
  }

  void declare_builtins(bool fragment) {
    const auto add = [&](const char* name, Type type, Storage storage) {
      Variable v;
      v.name = name;
      v.type = type;
      v.storage = storage;
      v.builtin = true;
      declare(std::move(v));
    };
    Type clip = make(Base::float_type);
    clip.array = true;
    if (fragment) {
      add("gl_FragCoord", make(Base::float_type, 4), Storage::input);
      add("gl_FrontFacing", make(Base::bool_type), Storage::input);
      add("gl_PointCoord", make(Base::float_type, 2), Storage::input);
      add("gl_PrimitiveID", make(Base::int_type), Storage::input);
      add("gl_FragDepth", make(Base::float_type), Storage::output);
      add("gl_ClipDistance", clip, Storage::input);
    } else {
      add("gl_Position", make(Base::float_type, 4), Storage::output);
      add("gl_PointSize", make(Base::float_type), Storage::output);
      add("gl_ClipDistance", clip, Storage::output);
      add("gl_VertexID", make(Base::int_type), Storage::input);
      add("gl_InstanceID", make(Base::int_type), Storage::input);
    }
  }

  // --- types ---
  bool type_ahead(std::size_t ahead = 0) const {
    const Token& t = peek(ahead);
    if (!t.identifier()) return false;
    return builtin_type(t.text) || structs_.contains(t.text) || t.text == "struct";
  }
  // A type: a built-in or struct name, or a struct defined here; then array brackets.
  Type type_specifier() {
    if (is("struct")) return struct_definition();
    const Token& name = expect_identifier();
    Type t;
    if (std::optional<Type> b = builtin_type(name.text)) t = *b;
    else if (structs_.contains(name.text)) t = struct_type(name.text);
    else throw Unreadable{};
    if (is("[")) {
      array_suffix();
      t.array = true;
    }
    return t;
  }
  Type struct_type(const std::string& name) const {
    Type t = make(Base::structure);
    t.name = name;
    return t;
  }
  Type struct_definition() {
    expect("struct");
    std::string name;
    if (peek().identifier()) name = expect_identifier().text;
    std::vector<Field> fields = member_list();
    if (name.empty()) name = "struct@" + std::to_string(structs_.size());
    structs_[name] = std::move(fields);
    return struct_type(name);
  }
  // { type a, b[2]; ... }
  std::vector<Field> member_list() {
    expect("{");
    std::vector<Field> fields;
    while (!accept("}")) {
      qualifiers();  // precision and layout qualifiers of members
      const Type type = type_specifier();
      do {
        const Token& name = expect_identifier();
        Type t = type;
        if (is("[")) {
          array_suffix();
          t.array = true;
        }
        fields.push_back({name.text, t});
      } while (accept(","));
      expect(";");
    }
    return fields;
  }
  void array_suffix() {
    while (accept("[")) {
      if (!is("]")) expression();
      expect("]");
    }
  }
  Type field_type(const Type& of, const std::string& field) const {
    const auto found = structs_.find(of.name);
    if (found == structs_.end()) return {};
    for (const Field& f : found->second)
      if (f.name == field) return f.type;
    return {};
  }

  Qualifiers qualifiers() {
    Qualifiers q;
    while (!at_end() && peek().identifier() && is_qualifier(peek().text)) {
      const std::string w = tokens()[pos_++].text;
      q.any = true;
      if (w == "const") q.constant = true;
      else if (w == "flat") q.flat = true;
      else if (w == "uniform") q.storage = Storage::uniform;
      else if (w == "in" || w == "attribute") q.storage = Storage::input;
      else if (w == "out") q.storage = Storage::output;
      else if (w == "varying") q.storage = fragment_ ? Storage::input : Storage::output;
      else if (w == "layout") layout(q);
    }
    return q;
  }
  void layout(Qualifiers& q) {
    expect("(");
    while (!accept(")")) {
      const Token& id = expect_identifier();
      if (accept("=")) {
        const Token& value = peek();
        Expression* e = conditional();
        if (id.text == "location" && e->kind == Expression::Kind::literal && value.kind == Token::Kind::number) {
          try {
            q.location = std::stoi(value.text, nullptr, 0);
          } catch (...) {
            q.location = -1;
          }
        }
      }
      if (!is(")")) expect(",");
    }
  }

  // --- declarations ---
  void external_declaration() {
    if (accept(";")) return;
    if (accept("precision")) {
      qualifiers();
      type_specifier();
      expect(";");
      return;
    }
    const Qualifiers q = qualifiers();
    // An interface block: a storage qualifier, a block name, then '{'.
    if (q.storage && peek().identifier() && !type_ahead() && is("{", 1)) {
      interface_block(q);
      return;
    }
    if (q.any && (is(";") || (peek().identifier() && !type_ahead()))) {
      // "invariant gl_Position;", "layout(...) in;": a redeclaration, nothing new. Text that
      // never ends it is unreadable (scripts/fuzz found this loop running past the end).
      while (!accept(";")) {
        if (at_end()) throw Unreadable{};
        ++pos_;
      }
      return;
    }
    const Type type = type_specifier();
    if (accept(";")) return;  // a struct definition alone
    const Token& name = expect_identifier();
    if (is("(")) {
      function(type, name.text);
      return;
    }
    Statement* s = statement(Statement::Kind::declaration);
    declarators(q, type, name, *s, true);
    syntax_.globals_.push_back({s, nullptr});
  }

  void interface_block(const Qualifiers& q) {
    const std::string block = "block:" + expect_identifier().text;
    std::vector<Field> fields = member_list();
    structs_[block] = fields;
    if (peek().identifier()) {
      const Token& instance = expect_identifier();
      Variable v;
      v.name = instance.text;
      v.type = make(Base::block);
      v.type.name = block;
      v.storage = *q.storage;
      v.flat = q.flat;
      v.offset = instance.offset;
      if (is("[")) {
        array_suffix();
        v.type.array = true;
      }
      declare(std::move(v));
    } else {
      for (const Field& f : fields) {
        Variable v;
        v.name = f.name;
        v.type = f.type;
        v.storage = *q.storage;
        v.flat = q.flat;
        v.block_member = true;
        declare(std::move(v));
      }
    }
    expect(";");
  }

  // name [array] [= init] {, name [array] [= init]} ;   (the first name already read)
  void declarators(const Qualifiers& q, const Type& type, const Token& first, Statement& s, bool global) {
    const Token* name = &first;
    while (true) {
      Variable v;
      v.name = name->text;
      v.type = type;
      v.offset = name->offset;
      v.flat = q.flat;
      v.location = q.location;
      v.storage = q.storage ? *q.storage : (global ? Storage::global : Storage::local);
      if (is("[")) {
        array_suffix();
        v.type.array = true;
      }
      if (accept("=")) {
        Expression* init = assignment();
        v.initialized = true;
        v.initializer_begin = init->begin;
        v.initializer_end = init->end;
        v.constant = q.constant && init->constant;
        // glslang keeps no node for a constant's or a uniform's initializer.
        if (!v.constant && v.storage != Storage::uniform) s.expressions.push_back(init);
      }
      declare(std::move(v));
      if (!accept(",")) break;
      name = &expect_identifier();
    }
    expect(";");
  }

  void function(const Type& returns, const std::string& name) {
    syntax_.functions_.push_back(std::make_unique<Function>());
    Function* f = syntax_.functions_.back().get();
    f->name = name;
    f->returns = returns;
    expect("(");
    scopes_.emplace_back();
    if (is("void") && is(")", 1)) ++pos_;
    while (!is(")")) {
      const Qualifiers q = qualifiers();
      Type t = type_specifier();
      if (peek().identifier()) {
        const Token& pname = expect_identifier();
        if (is("[")) {
          array_suffix();
          t.array = true;
        }
        Variable v;
        v.name = pname.text;
        v.type = t;
        v.storage = Storage::parameter;
        v.offset = pname.offset;
        declare(std::move(v));
      }
      (void)q;
      f->parameters.push_back(t);
      if (!is(")")) expect(",");
    }
    expect(")");
    functions_.insert({name, f});  // declared before its body: recursion reads it
    if (!accept(";")) f->body = block(false);
    scopes_.pop_back();
    if (f->body != nullptr) syntax_.globals_.push_back({nullptr, f});
  }

  // --- statements ---
  Statement* block(bool own_scope = true) {
    expect("{");
    if (own_scope) scopes_.emplace_back();
    Statement* s = statement(Statement::Kind::block);
    while (!accept("}")) {
      if (at_end()) throw Unreadable{};
      s->statements.push_back(statement_());
    }
    if (own_scope) scopes_.pop_back();
    return s;
  }

  bool declaration_ahead() const {
    if (!peek().identifier()) return false;
    if (is_qualifier(peek().text) || peek().text == "struct" || peek().text == "precision") return true;
    if (!type_ahead()) return false;
    // "vec3 n", "float[3] w", but not "vec3(...)" or "S(...)"
    if (peek(1).identifier()) return true;
    if (!is("[", 1)) return false;
    std::size_t k = 1;
    int depth = 0;
    for (; pos_ + k < tokens().size(); ++k) {
      if (is("[", k)) ++depth;
      else if (is("]", k) && --depth == 0) break;
    }
    return peek(k + 1).identifier();
  }

  Statement* local_declaration() {
    Statement* s = statement(Statement::Kind::declaration);
    if (accept("precision")) {
      qualifiers();
      type_specifier();
      expect(";");
      return s;
    }
    const Qualifiers q = qualifiers();
    const Type type = type_specifier();
    if (accept(";")) return s;
    const Token& name = expect_identifier();
    declarators(q, type, name, *s, false);
    return s;
  }

  Statement* statement_() {
    const Deeper deeper(depth_);
    if (is("{")) return block();
    if (accept(";")) return statement(Statement::Kind::other);
    if (accept("if")) {
      Statement* s = statement(Statement::Kind::selection);
      s->expressions.push_back(parenthesized());
      s->statements.push_back(scoped_statement());
      if (accept("else")) s->statements.push_back(scoped_statement());
      return s;
    }
    if (accept("for")) {
      Statement* s = statement(Statement::Kind::loop);
      expect("(");
      scopes_.emplace_back();
      // glslang's tree: init, condition, body, step.
      Statement* init = nullptr;
      if (declaration_ahead()) init = local_declaration();
      else {
        init = statement(Statement::Kind::expression);
        if (!is(";")) init->expressions.push_back(expression());
        expect(";");
      }
      Expression* condition = is(";") ? nullptr : expression();
      expect(";");
      Expression* step = is(")") ? nullptr : expression();
      expect(")");
      Statement* body = scoped_statement();
      scopes_.pop_back();
      s->statements = {init, body};
      s->expressions = {condition, step};
      s->order = {false, true, false, true};
      return s;
    }
    if (accept("while")) {
      Statement* s = statement(Statement::Kind::loop);
      s->expressions.push_back(parenthesized());
      s->statements.push_back(scoped_statement());
      return s;
    }
    if (accept("do")) {
      Statement* s = statement(Statement::Kind::loop);
      Statement* body = scoped_statement();
      expect("while");
      s->expressions.push_back(parenthesized());
      expect(";");
      s->statements.push_back(body);  // glslang visits the test first
      return s;
    }
    if (accept("switch")) {
      Statement* s = statement(Statement::Kind::other);
      s->expressions.push_back(parenthesized());
      s->statements.push_back(block());
      return s;
    }
    if (accept("case")) {
      Statement* s = statement(Statement::Kind::other);
      conditional();  // a constant
      expect(":");
      return s;
    }
    if (is("default") && is(":", 1)) {
      pos_ += 2;
      return statement(Statement::Kind::other);
    }
    if (accept("return")) {
      Statement* s = statement(Statement::Kind::branch);
      if (!is(";")) s->expressions.push_back(expression());
      expect(";");
      return s;
    }
    if (accept("break") || accept("continue") || accept("discard")) {
      expect(";");
      return statement(Statement::Kind::branch);
    }
    if (declaration_ahead()) return local_declaration();
    Statement* s = statement(Statement::Kind::expression);
    s->expressions.push_back(expression());
    expect(";");
    return s;
  }
  Expression* parenthesized() {
    expect("(");
    Expression* e = expression();
    expect(")");
    return e;
  }
  // The body of an if or a loop: a scope of its own even without braces.
  Statement* scoped_statement() {
    scopes_.emplace_back();
    Statement* s = statement_();
    scopes_.pop_back();
    return s;
  }

  // --- expressions, by precedence ---
  Expression* expression() {
    Expression* left = assignment();
    while (is(",")) {
      ++pos_;
      Expression* right = assignment();
      Expression* e = node(Expression::Kind::comma, left->begin);
      e->op = ",";
      e->operands = {left, right};
      e->end = right->end;
      e->type = right->type;
      left = e;
    }
    return left;
  }

  Expression* assignment() {
    Expression* left = conditional();
    static const std::set<std::string> ops = {"=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=", "^=", "|="};
    if (!at_end() && peek().kind == Token::Kind::mark && ops.contains(peek().text)) {
      const std::string op = tokens()[pos_++].text;
      Expression* right = assignment();
      Expression* e = node(Expression::Kind::assignment, left->begin);
      e->op = op;
      e->operands = {left, right};
      e->end = right->end;
      e->type = left->type;
      return e;
    }
    return left;
  }

  Expression* conditional() {
    Expression* condition = binary(0);
    if (!is("?")) return condition;
    ++pos_;
    Expression* then = assignment();
    expect(":");
    Expression* otherwise = assignment();
    Expression* e = node(Expression::Kind::conditional, condition->begin);
    e->op = "?:";
    e->operands = {condition, then, otherwise};
    e->end = otherwise->end;
    e->type = then->type;
    e->constant = condition->constant && then->constant && otherwise->constant;
    return e;
  }

  static int precedence(const std::string& op) {
    static const std::map<std::string, int> levels = {
        {"||", 1}, {"^^", 2}, {"&&", 3}, {"|", 4},  {"^", 5},  {"&", 6},  {"==", 7}, {"!=", 7},
        {"<", 8},  {">", 8},  {"<=", 8}, {">=", 8}, {"<<", 9}, {">>", 9}, {"+", 10}, {"-", 10},
        {"*", 11}, {"/", 11}, {"%", 11}};
    const auto found = levels.find(op);
    return found == levels.end() ? -1 : found->second;
  }

  Expression* binary(int min_level) {
    Expression* left = unary();
    while (!at_end() && peek().kind == Token::Kind::mark) {
      const std::string op = peek().text;
      const int level = precedence(op);
      if (level < 0 || level < min_level) break;
      ++pos_;
      Expression* right = binary(level + 1);
      Expression* e = node(Expression::Kind::binary, left->begin);
      e->op = op;
      e->operands = {left, right};
      e->end = right->end;
      e->constant = left->constant && right->constant;
      if (level >= 10 || op == "&" || op == "|" || op == "^") e->type = arithmetic(op, left->type, right->type);
      else if (op == "<<" || op == ">>") e->type = left->type;
      else e->type = make(Base::bool_type);
      left = e;
    }
    return left;
  }

  // Nesting deeper than any shader's: an input made to exhaust the stack is unreadable instead.
  struct Deeper {
    explicit Deeper(int& depth) : depth_(depth) {
      if (++depth_ > kMaxDepth) throw Unreadable{};
    }
    ~Deeper() { --depth_; }
    int& depth_;
  };
  static constexpr int kMaxDepth = 200;

  Expression* unary() {
    const Deeper deeper(depth_);
    if (!at_end() && peek().kind == Token::Kind::mark &&
        (is("-") || is("+") || is("!") || is("~") || is("++") || is("--"))) {
      const Token& op = tokens()[pos_++];
      Expression* operand = unary();
      Expression* e = node(Expression::Kind::prefix, op.offset);
      e->op = op.text;
      e->operands = {operand};
      e->end = operand->end;
      e->type = op.text == "!" ? make(Base::bool_type) : operand->type;
      e->constant = operand->constant && op.text != "++" && op.text != "--";
      return e;
    }
    return postfix(primary());
  }

  Expression* primary() {
    if (at_end()) throw Unreadable{};
    const Token& t = peek();
    const std::size_t index = pos_;
    if (t.kind == Token::Kind::number) {
      ++pos_;
      Expression* e = node(Expression::Kind::literal, t.offset);
      e->op = t.text;
      e->end = t.offset + t.text.size();
      e->constant = true;
      e->type = make(literal_base(t.text));
      return e;
    }
    if (accept("(")) {
      Expression* inner = expression();
      expect(")");
      return inner;  // parentheses make no node, as in glslang's tree
    }
    if (!t.identifier()) throw Unreadable{};
    if (t.text == "true" || t.text == "false") {
      ++pos_;
      Expression* e = node(Expression::Kind::literal, t.offset);
      e->op = t.text;
      e->end = t.offset + t.text.size();
      e->constant = true;
      e->type = make(Base::bool_type);
      return e;
    }
    // A constructor: a type (maybe an array type) followed by '('.
    if (type_ahead() && t.text != "struct") {
      ++pos_;
      Type type = builtin_type(t.text) ? *builtin_type(t.text) : struct_type(t.text);
      if (is("[")) {
        array_suffix();
        type.array = true;
      }
      if (!is("(")) throw Unreadable{};
      Expression* e = call(t, index, Expression::Callee::constructor);
      e->type = type;
      return e;
    }
    ++pos_;
    if (is("(")) {
      const bool user = functions_.contains(t.text);
      Expression* e = call(t, index, user ? Expression::Callee::function : Expression::Callee::builtin);
      if (user) {
        const auto [first, last] = functions_.equal_range(t.text);
        e->type = first->second->returns;
        for (auto f = first; f != last; ++f)
          if (f->second->parameters.size() == e->operands.size()) {
            e->type = f->second->returns;
            break;
          }
      } else {
        e->type = builtin_result(t.text, e->operands);
        e->constant = e->constant && !never_folded(t.text);
      }
      return e;
    }
    Expression* e = node(Expression::Kind::identifier, t.offset);
    e->op = t.text;
    e->token = index;
    e->end = t.offset + t.text.size();
    e->variable = lookup(t.text);
    if (e->variable != nullptr) {
      e->type = e->variable->type;
      e->constant = e->variable->constant;
    }
    return e;
  }

  static Base literal_base(const std::string& text) {
    const bool hex = text.size() > 1 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
    const char last = text.back();
    if (!hex && (text.ends_with("lf") || text.ends_with("LF"))) return Base::double_type;
    if (!hex && (text.find_first_of(".eE") != std::string::npos || last == 'f' || last == 'F'))
      return Base::float_type;
    return last == 'u' || last == 'U' ? Base::uint_type : Base::int_type;
  }

  // name ( args ): the name's token at `index`, `pos_` at '('.
  Expression* call(const Token& name, std::size_t index, Expression::Callee callee) {
    Expression* e = node(Expression::Kind::call, name.offset);
    e->op = name.text;
    e->token = index;
    e->callee = callee;
    expect("(");
    if (is("void") && is(")", 1)) ++pos_;
    while (!is(")")) {
      e->operands.push_back(assignment());
      if (!is(")")) expect(",");
    }
    expect(")");
    e->end = end_of_previous();
    e->constant = !e->operands.empty() && callee != Expression::Callee::function &&
                  std::all_of(e->operands.begin(), e->operands.end(), [](const Expression* a) { return a->constant; });
    return e;
  }

  Expression* postfix(Expression* e) {
    while (true) {
      if (is("[")) {
        ++pos_;
        Expression* i = expression();
        expect("]");
        Expression* x = node(Expression::Kind::index, e->begin);
        x->op = "[]";
        x->operands = {e, i};
        x->end = end_of_previous();
        x->constant = e->constant && i->constant;
        if (e->type.array) {
          x->type = e->type;
          x->type.array = false;
        } else if (e->type.matrix()) {
          x->type = make(e->type.base, e->type.rows);
        } else if (e->type.vector()) {
          x->type = make(e->type.base);
        }
        e = x;
      } else if (is(".")) {
        ++pos_;
        const Token& field = expect_identifier();
        if (is("(")) {  // a method: .length()
          ++pos_;
          expect(")");
          Expression* x = node(Expression::Kind::call, e->begin);
          x->op = field.text;
          x->callee = Expression::Callee::method;
          x->operands = {e};
          x->end = end_of_previous();
          x->type = make(Base::int_type);
          x->constant = e->type.array;
          e = x;
          continue;
        }
        Expression* x = node(Expression::Kind::member, e->begin);
        x->op = field.text;
        x->operands = {e};
        x->end = field.offset + field.text.size();
        x->constant = e->constant;
        if (e->type.base == Base::structure || e->type.base == Base::block) {
          if (!e->type.array) x->type = field_type(e->type, field.text);
        } else if ((e->type.scalar() || e->type.vector()) && field.text.size() <= 4) {
          x->type = make(e->type.base, static_cast<int>(field.text.size()));
        }
        e = x;
      } else if (is("++") || is("--")) {
        const Token& op = tokens()[pos_++];
        Expression* x = node(Expression::Kind::postfix, e->begin);
        x->op = op.text;
        x->operands = {e};
        x->end = op.offset + op.text.size();
        x->type = e->type;
        e = x;
      } else {
        return e;
      }
    }
  }

 private:
  bool fragment_;  // the stage: which built-ins exist, and what `varying` declares
  Syntax syntax_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  std::vector<std::map<std::string, const Variable*>> scopes_;
  std::map<std::string, std::vector<Field>> structs_;
  std::multimap<std::string, const Function*> functions_;
};

std::optional<Syntax> Syntax::read(const std::string& text, bool stage_is_fragment) {
  return Parser(text, stage_is_fragment).run();
}

}  // namespace grader::frontend::glsl
