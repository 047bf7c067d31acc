// GLSL's syntax read from the text, with the place of every token: the declarations, statements
// and expressions of a shader, each identifier resolved to its declaration, and the type of every
// expression and whether it is a compile-time constant (what glslang folds). The mutation
// operators (frontend/mutants.cpp) find their sites here and edit the text at these places.
//
// It reads the GLSL 3.30 core language of one stage that glslang has already accepted; it is not
// a compiler and checks little: glslang stays the judge of what is valid (docs/platform.md,
// "glslang"). What it does not model it leaves unknown (a type it cannot tell, a construct it
// does not read), and a site that needs it is left out. Macros are not expanded and preprocessor
// lines are skipped: text inside #if 0 is read as if it were code.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace grader::frontend::glsl {

// A mark of the text: an identifier or keyword, a number, or an operator or punctuation mark
// ("<<=", "++", "("). Comments and preprocessor lines are left out.
struct Token {
  enum class Kind { identifier, number, mark };
  std::string text;
  std::size_t offset = 0;
  Kind kind = Kind::mark;
  bool identifier() const { return kind == Kind::identifier; }
};
std::vector<Token> tokenize(const std::string& text);

struct Type {
  enum class Base { unknown, void_type, float_type, double_type, int_type, uint_type, bool_type, sampler,
                    structure, block };
  Base base = Base::unknown;
  int rows = 1;     // the components of a vector; the rows of a matrix
  int columns = 0;  // a matrix's columns; 0 for any other type
  bool array = false;
  std::string name;  // a struct's or block's name

  bool known() const { return base != Base::unknown; }
  bool numeric() const;  // float, double, int or uint, not an array
  bool scalar() const { return numeric_or_bool() && columns == 0 && rows == 1; }
  bool vector() const { return numeric_or_bool() && columns == 0 && rows > 1; }
  bool matrix() const { return numeric() && columns > 0; }
  // "float", "vec3", "mat4", "mat2x3" for a float type that is no array; empty for any other.
  std::string float_name() const;

 private:
  bool numeric_or_bool() const { return !array && (numeric() || base == Base::bool_type); }
};

enum class Storage { local, parameter, global, uniform, input, output };

struct Variable {
  std::string name;
  Type type;
  Storage storage = Storage::local;
  bool constant = false;      // const with a constant initializer: glslang reads its value, not it
  bool flat = false;          // interpolation qualifier flat
  bool block_member = false;  // a member of an interface block without an instance name
  bool builtin = false;       // gl_Position, gl_FragCoord, ...
  int location = -1;          // layout(location = N), where given
  std::size_t offset = 0;     // where its name is declared
  // Its initializer's text, [initializer_begin, initializer_end), where it has one
  // (`uniform vec3 x = vec3(1.0, 0.0, 0.0);` keeps that value when nothing sets it).
  bool initialized = false;
  std::size_t initializer_begin = 0, initializer_end = 0;
};

struct Expression {
  enum class Kind { identifier, literal, call, member, index, prefix, postfix, binary, assignment,
                    conditional, comma };
  enum class Callee { none, constructor, builtin, function, method };  // method: a.length()
  Kind kind = Kind::literal;
  std::string op;  // the operator; a call's name; a member's name
  std::size_t begin = 0, end = 0;  // the text it spans
  std::size_t token = 0;           // an identifier's or a call's name: the index of its token
  std::vector<Expression*> operands;  // a call's arguments; left, right; condition, then, else

  // What the reading found out.
  Type type;
  bool constant = false;              // a compile-time constant: glslang folds it to its value
  const Variable* variable = nullptr;  // what an identifier names
  Callee callee = Callee::none;
};

struct Statement {
  enum class Kind { block, declaration, expression, selection, loop, branch, other };
  Kind kind = Kind::other;
  // In the order glslang's tree holds them (a for loop's init, condition, body, then step).
  std::vector<Expression*> expressions;  // declarations: the initializers, in order
  std::vector<Statement*> statements;
  // Statement::loop: expressions and statements interleave as [init] cond body step, so the
  // walk is given in `order`: for each entry, an expression (true) or a statement (false).
  std::vector<bool> order;
};

struct Function {
  std::string name;
  Type returns;
  std::vector<Type> parameters;
  Statement* body = nullptr;  // null for a prototype
};

// One stage's text, read.
class Syntax {
 public:
  // Reads `text`; `stage_is_fragment` decides which built-in variables exist. Returns nothing
  // where the text holds what this reader does not read (the caller then finds no sites).
  static std::optional<Syntax> read(const std::string& text, bool stage_is_fragment);

  const std::vector<Token>& tokens() const { return tokens_; }
  // Global statements (declarations with initializers) and functions with a body, in the
  // text's order: each entry is one or the other.
  struct Global {
    Statement* statement = nullptr;
    const Function* function = nullptr;
  };
  const std::vector<Global>& globals() const { return globals_; }
  // Every global variable (uniforms, inputs, outputs, globals; interface-block instances and
  // the members of blocks without an instance name), in the order declared.
  const std::vector<const Variable*>& global_variables() const { return global_variables_; }

  Syntax(Syntax&&) noexcept;
  Syntax& operator=(Syntax&&) noexcept;
  ~Syntax();

 private:
  Syntax();
  friend class Parser;
  std::vector<Token> tokens_;
  std::vector<Global> globals_;
  std::vector<const Variable*> global_variables_;
  // Owners of the nodes.
  std::vector<std::unique_ptr<Expression>> expressions_;
  std::vector<std::unique_ptr<Statement>> statements_;
  std::vector<std::unique_ptr<Variable>> variables_;
  std::vector<std::unique_ptr<Function>> functions_;
};

// Calls `on` on every expression of the syntax in glslang's traversal order (pre-order: an
// expression before its operands, left to right; a loop's condition and body before its step).
// When `on` returns false, the expression's operands are not visited.
template <class On>
void walk(const Expression* e, On&& on) {
  if (e == nullptr || !on(e)) return;
  for (const Expression* operand : e->operands) walk(operand, on);
}
template <class On>
void walk(const Statement* s, On&& on) {
  if (s == nullptr) return;
  if (!s->order.empty()) {
    std::size_t ei = 0, si = 0;
    for (bool expression : s->order) {
      if (expression) walk(s->expressions[ei++], on);
      else walk(s->statements[si++], on);
    }
    return;
  }
  for (const Expression* e : s->expressions) walk(e, on);
  for (const Statement* child : s->statements) walk(child, on);
}
template <class On>
void walk(const Syntax& syntax, On&& on) {
  for (const Syntax::Global& g : syntax.globals()) {
    if (g.function != nullptr) walk(g.function->body, on);
    else walk(g.statement, on);
  }
}

}  // namespace grader::frontend::glsl
