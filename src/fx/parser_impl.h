// The parser's class, shared by its three parts (internal to src/fx/):
//   parser.cpp         token helpers, types, declarations, the top level
//   parser_expr.cpp    statements and expressions
//   parser_effect.cpp  annotations, techniques, passes, state blocks, compile targets
#pragma once

#include <algorithm>
#include <initializer_list>
#include <string>
#include <unordered_map>
#include <vector>

#include "fx/parser.h"

namespace fxr::fx::detail {

// HLSL words that cannot name a variable, function, parameter, field or type. `technique`
// matches in any case; the others as written (d3d9-reference.md §6.1, vkd3d hlsl.l).
bool is_reserved_word(const std::string& s);

class Parser {
 public:
  Parser(const TokenList& toks, Ast& ast, Diagnostics& diags, const std::vector<PragmaDirective>& pragmas)
      : toks_(toks), ast_(ast), diags_(diags), pragmas_(pragmas) {}
  void run();

  // ---- token helpers (parser.cpp) -------------------------------------------------------
  // Once parsing has stopped (too_deep_), every token is the end of the file and no more
  // diagnostics are recorded.
  const Token& peek(size_t k = 0) const {
    if (too_deep_) return toks_.back();
    size_t i = pos_ + k;
    return i < toks_.size() ? toks_[i] : toks_.back();
  }
  // Past the end, or stopped: nesting beyond the limits ends the parse (E2017).
  bool at_end() const { return too_deep_ || pos_ >= toks_.size() || peek().kind == TokenKind::EndOfFile; }
  const Token& advance() {
    const Token& t = peek();
    if (!at_end()) ++pos_;
    return t;
  }
  bool accept(const char* p);
  bool accept_ident(const char* s);
  bool expect(const char* p);
  std::string found() const;
  Diagnostics& diag() { return too_deep_ ? sink_ : diags_; }
  void error_here(const char* code, std::string msg) { diag().error(code, peek().loc, std::move(msg)); }
  std::string expect_ident(const char* what);
  // A declared name: an identifier that is not a reserved word (E2008 otherwise).
  std::string expect_name(const char* what);
  void recover();
  void skip_balanced();  // skips one ( ) / [ ] / { } / < > group starting at the current token

  // ---- types (parser.cpp) -------------------------------------------------------------------
  bool is_type_name(const Token& t) const;   // a type, not a modifier
  bool struct_definition_ahead() const;
  bool is_type_start(size_t k = 0) const;    // a type or a modifier that starts a declaration
  static bool is_storage_word(const std::string& s);
  static uint32_t storage_flag(const std::string& s);
  uint32_t parse_storage();
  bool parse_type(Type* out, bool allow_struct_def = true);
  int parse_dimension();
  StructDecl* parse_struct();
  // [N][M]... after a name; `[]` sets *implicit (when allowed).
  void parse_array_suffix(Type* t, bool* implicit = nullptr,
                          std::vector<VarDecl::PendingSize>* pending = nullptr);
  int fold_int(const Expr* e) const;
  void apply_packing(uint32_t storage, Type* t);

  // ---- declarations (parser.cpp) ------------------------------------------------------------
  void top_level();
  void parse_typedef();
  void parse_cbuffer();
  void declaration();
  std::vector<std::string> parse_attributes();
  void global_vars(uint32_t storage, const Type& base);
  VarDecl* parse_var_tail(uint32_t storage, const Type& base, bool global);
  void parse_function(const Type& ret, uint32_t storage, std::vector<std::string> attrs);
  void parse_register_args(std::string* out);

  // ---- effect syntax (parser_effect.cpp) --------------------------------------------------
  std::vector<Annotation> parse_annotations();
  bool at_technique_keyword() const;
  void parse_technique(const std::string& group);
  void parse_fxgroup();
  std::vector<StateAssignment*> parse_state_block();
  std::vector<StateAssignment*> parse_state_blocks(const Type& t);
  StateAssignment* parse_state_entry();
  Expr* parse_state_value();
  Expr* parse_compile();         // compile PROFILE fn(args)
  Expr* parse_compile_shader();  // CompileShader(PROFILE, fn(args))
  InitListExpr* parse_sampler_state_value();
  void skip_asm_block(SourceLoc at);

  // ---- statements (parser_expr.cpp) -----------------------------------------------------
  BlockStmt* parse_block();
  bool looks_like_decl() const;
  Stmt* parse_stmt();
  Stmt* parse_stmt_inner();
  Stmt* parse_decl_stmt();

  // ---- expressions (parser_expr.cpp) ----------------------------------------------------
  Expr* parse_initializer();
  Expr* parse_init_list();
  Expr* parse_expr();
  Expr* parse_assign();
  Expr* parse_ternary();
  Expr* parse_binary(int min_prec);
  Expr* parse_unary();
  Expr* parse_postfix();
  Expr* parse_primary();
  // After '(': arguments up to and including ')'. False (reported) on a syntax error.
  bool parse_call_args(std::vector<Expr*>* args);

  // ---- nesting limits ---------------------------------------------------------------------
  // Recursive constructs (parentheses, unary chains, blocks, brace lists, state blocks) may
  // nest kMaxNesting deep, and an expression tree (chains such as a+b+c... or v.x.x.x
  // included) kMaxExprDepth deep: the checker and lowering walk trees recursively.
  static constexpr int kMaxNesting = 100;
  static constexpr int kMaxExprDepth = 512;
  struct Nest {
    Parser& p;
    explicit Nest(Parser& parser) : p(parser) {
      if (++p.depth_ > kMaxNesting) p.too_deep(p.peek().loc);
    }
    ~Nest() { --p.depth_; }
  };
  void too_deep(SourceLoc at);
  // Records the depth of a new node from its children's; returns the node.
  template <class T>
  T* track(T* e, std::initializer_list<const Expr*> kids) {
    int d = 0;
    for (const Expr* k : kids) d = std::max(d, depth_of(k));
    return set_depth(e, d + 1);
  }
  template <class T>
  T* track_all(T* e, const std::vector<Expr*>& kids) {
    int d = 0;
    for (const Expr* k : kids) d = std::max(d, depth_of(k));
    return set_depth(e, d + 1);
  }
  int depth_of(const Expr* e) const {
    auto it = e ? expr_depth_.find(e) : expr_depth_.end();
    return it == expr_depth_.end() ? 1 : it->second;
  }
  template <class T>
  T* set_depth(T* e, int d) {
    expr_depth_[e] = d;
    if (d > kMaxExprDepth) too_deep(e->loc);
    return e;
  }

  const TokenList& toks_;
  Ast& ast_;
  Diagnostics& diags_;
  const std::vector<PragmaDirective>& pragmas_;
  size_t pos_ = 0;
  int function_depth_ = 0;  // > 0 inside a function body
  // Inside `< ... >` (annotation values, <ref> states) a '>' at parenthesis depth 0 ends
  // the expression instead of being an operator.
  bool stop_at_greater_ = false;
  int depth_ = 0;
  bool too_deep_ = false;
  Diagnostics sink_;  // where diagnostics go once parsing has stopped
  std::unordered_map<const Expr*, int> expr_depth_;
  std::unordered_map<std::string, Type> typedefs_;
  std::unordered_map<std::string, StructDecl*> structs_;
  // Integer constants visible to array sizes: `static const int N = 4;` and macros.
  std::unordered_map<std::string, const Expr*> int_constants_;
};

}  // namespace fxr::fx::detail
