// Statements and expressions of the parser (HLSL, d3d9-reference.md §5): blocks, local
// declarations, if / for / while / do / switch / return / break / continue / discard with
// their attributes, and expressions by precedence (assignment, ?:, binary, unary, casts,
// postfix member / index / method calls, constructors, literals).
#include "fx/parser_impl.h"

namespace fxr::fx::detail {

// ---- statements --------------------------------------------------------------------------
BlockStmt* Parser::parse_block() {
  auto* b = ast_.make<BlockStmt>(peek().loc);
  if (!expect("{")) return b;
  while (!at_end() && !peek().is_punct("}")) {
    size_t before = pos_;
    Stmt* s = parse_stmt();
    if (s) b->stmts.push_back(s);
    if (pos_ == before) advance();
  }
  expect("}");
  return b;
}

bool Parser::looks_like_decl() const {
  size_t k = 0;
  while (peek(k).kind == TokenKind::Identifier && is_storage_word(peek(k).text)) ++k;
  if (k > 0) return true;
  const Token& t = peek(0);
  if (t.is_ident("struct")) return true;
  if (!is_type_name(t)) return false;
  if (peek(1).is_punct("<")) {
    // vector<float, 3> v / Texture2D<float4> t, but vector<float, 3>(...) constructs.
    size_t j = 1;
    int depth = 0;
    for (; j < 64; ++j) {
      const Token& x = peek(j);
      if (x.is(TokenKind::EndOfFile) || x.is_punct(";")) return false;
      if (x.is_punct("<")) ++depth;
      if (x.is_punct(">") && --depth == 0) break;
    }
    return peek(j + 1).kind == TokenKind::Identifier;
  }
  if (t.is_ident("unsigned")) return true;
  return peek(1).kind == TokenKind::Identifier;
}

Stmt* Parser::parse_stmt() {
  Nest nest(*this);
  std::vector<std::string> attrs = parse_attributes();
  Stmt* s = parse_stmt_inner();
  if (s) s->attributes = std::move(attrs);
  return s;
}

Stmt* Parser::parse_stmt_inner() {
  const Token& t = peek();
  SourceLoc loc = t.loc;
  if (t.is_punct("{")) return parse_block();
  if (accept(";")) return ast_.make<SimpleStmt>(StmtKind::Empty, loc);
  if (t.is_ident("if")) {
    advance();
    expect("(");
    Expr* c = parse_expr();
    expect(")");
    if (!c) {
      recover();
      return nullptr;
    }
    auto* s = ast_.make<IfStmt>(loc, c, parse_stmt());
    if (accept_ident("else")) s->else_stmt = parse_stmt();
    return s;
  }
  if (t.is_ident("for")) {
    advance();
    auto* f = ast_.make<ForStmt>(loc);
    expect("(");
    if (!accept(";")) {
      if (looks_like_decl()) {
        f->init = parse_decl_stmt();
      } else {
        Expr* e = parse_expr();
        if (e) f->init = ast_.make<ExprStmt>(e->loc, e);
        expect(";");
      }
    }
    if (!peek().is_punct(";")) f->cond = parse_expr();
    expect(";");
    if (!peek().is_punct(")")) f->step = parse_expr();
    expect(")");
    f->body = parse_stmt();
    return f;
  }
  if (t.is_ident("while")) {
    advance();
    expect("(");
    Expr* c = parse_expr();
    expect(")");
    if (!c) {
      recover();
      return nullptr;
    }
    return ast_.make<WhileStmt>(StmtKind::While, loc, c, parse_stmt());
  }
  if (t.is_ident("do")) {
    advance();
    Stmt* body = parse_stmt();
    if (!accept_ident("while")) error_here("E2001", "expected 'while'" + found());
    expect("(");
    Expr* c = parse_expr();
    expect(")");
    expect(";");
    if (!c) return body;
    return ast_.make<WhileStmt>(StmtKind::DoWhile, loc, c, body);
  }
  if (t.is_ident("return")) {
    advance();
    auto* r = ast_.make<ReturnStmt>(loc);
    if (!peek().is_punct(";")) r->value = parse_expr();
    if (!expect(";")) recover();
    return r;
  }
  if (t.is_ident("break") || t.is_ident("continue") || t.is_ident("discard")) {
    StmtKind k = t.is_ident("break") ? StmtKind::Break
                 : t.is_ident("continue") ? StmtKind::Continue : StmtKind::Discard;
    advance();
    expect(";");
    return ast_.make<SimpleStmt>(k, loc);
  }
  if (t.is_ident("switch")) {
    advance();
    expect("(");
    Expr* v = parse_expr();
    expect(")");
    if (!v) {
      recover();
      return nullptr;
    }
    auto* sw = ast_.make<SwitchStmt>(loc, v);
    if (!expect("{")) return sw;
    while (!at_end() && !peek().is_punct("}")) {
      SwitchCase c;
      if (accept_ident("case")) {
        c.value = parse_ternary();
      } else if (!accept_ident("default")) {
        error_here("E2001", "expected 'case' or 'default'" + found());
        size_t before = pos_;
        recover();
        if (pos_ == before) advance();
        continue;
      }
      expect(":");
      while (!at_end() && !peek().is_punct("}") && !peek().is_ident("case") &&
             !peek().is_ident("default")) {
        size_t before = pos_;
        if (Stmt* s = parse_stmt()) c.stmts.push_back(s);
        if (pos_ == before) advance();
      }
      sw->cases.push_back(std::move(c));
    }
    expect("}");
    return sw;
  }
  if (t.is_ident("typedef")) {
    parse_typedef();
    return ast_.make<SimpleStmt>(StmtKind::Empty, loc);
  }
  if (t.is_ident("else") || t.is_ident("case") || t.is_ident("default")) {
    diag().error("E2001", loc, "'" + t.text + "' without a matching statement");
    advance();
    return nullptr;
  }
  if (looks_like_decl()) return parse_decl_stmt();
  Expr* e = parse_expr();
  if (!e) {
    recover();
    return nullptr;
  }
  if (!expect(";")) recover();
  return ast_.make<ExprStmt>(loc, e);
}

Stmt* Parser::parse_decl_stmt() {
  auto* d = ast_.make<DeclStmt>(peek().loc);
  uint32_t storage = parse_storage();
  if (peek().is_ident("struct") && struct_definition_ahead()) {
    Type st;
    if (!parse_type(&st)) {
      recover();
      return d;
    }
    if (accept(";")) return d;
    storage |= parse_storage();
    do {
      VarDecl* v = parse_var_tail(storage, st, false);
      if (!v) {
        recover();
        return d;
      }
      d->vars.push_back(v);
    } while (accept(","));
    if (!expect(";")) recover();
    return d;
  }
  Type t;
  if (!parse_type(&t)) {
    recover();
    return d;
  }
  storage |= parse_storage();
  do {
    VarDecl* v = parse_var_tail(storage, t, false);
    if (!v) {
      recover();
      return d;
    }
    d->vars.push_back(v);
  } while (accept(","));
  if (!expect(";")) recover();
  return d;
}

// ---- expressions -------------------------------------------------------------------------
Expr* Parser::parse_initializer() {
  if (peek().is_punct("{")) return parse_init_list();
  if (peek().is_ident("sampler_state") || peek().is_ident("stateblock_state")) {
    if (function_depth_ > 0)
      diag().error("E2011", peek().loc, "a state block is not allowed inside a function");
    return parse_sampler_state_value();
  }
  return parse_assign();
}

Expr* Parser::parse_init_list() {
  Nest nest(*this);
  auto* l = ast_.make<InitListExpr>(advance().loc);
  bool saved = stop_at_greater_;
  stop_at_greater_ = false;
  while (!at_end() && !peek().is_punct("}")) {
    Expr* e = parse_initializer();
    if (!e) {
      stop_at_greater_ = saved;
      return nullptr;
    }
    l->items.push_back(e);
    if (!accept(",")) break;
  }
  stop_at_greater_ = saved;
  if (!expect("}")) return nullptr;
  return track_all(l, l->items);
}

Expr* Parser::parse_expr() {
  Expr* e = parse_assign();
  while (e && peek().is_punct(",")) {
    SourceLoc l = advance().loc;
    Expr* r = parse_assign();
    if (!r) return nullptr;
    e = track(ast_.make<BinaryExpr>(l, BinaryOp::Comma, e, r), {e, r});
  }
  return e;
}

Expr* Parser::parse_assign() {
  Nest nest(*this);
  Expr* lhs = parse_ternary();
  if (!lhs) return nullptr;
  static const std::pair<const char*, BinaryOp> compound[] = {
      {"+=", BinaryOp::Add}, {"-=", BinaryOp::Sub}, {"*=", BinaryOp::Mul},
      {"/=", BinaryOp::Div}, {"%=", BinaryOp::Mod}, {"&=", BinaryOp::BitAnd},
      {"|=", BinaryOp::BitOr}, {"^=", BinaryOp::BitXor}, {"<<=", BinaryOp::Shl},
      {">>=", BinaryOp::Shr}};
  if (peek().is_punct("=")) {
    SourceLoc l = advance().loc;
    Expr* rhs = peek().is_punct("{") ? parse_init_list() : parse_assign();
    if (!rhs) return nullptr;
    return track(ast_.make<AssignExpr>(l, lhs, rhs), {lhs, rhs});
  }
  for (const auto& [p, op] : compound) {
    if (peek().is_punct(p)) {
      SourceLoc l = advance().loc;
      Expr* rhs = parse_assign();
      if (!rhs) return nullptr;
      auto* a = ast_.make<AssignExpr>(l, lhs, rhs);
      a->compound = true;
      a->op = op;
      return track(a, {lhs, rhs});
    }
  }
  return lhs;
}

Expr* Parser::parse_ternary() {
  Expr* c = parse_binary(0);
  if (!c || !peek().is_punct("?")) return c;
  SourceLoc l = advance().loc;
  Expr* a = parse_assign();
  if (!a || !expect(":")) return nullptr;
  Expr* b = parse_assign();
  if (!b) return nullptr;
  return track(ast_.make<TernaryExpr>(l, c, a, b), {c, a, b});
}

namespace {
struct BinInfo {
  const char* p;
  BinaryOp op;
  int prec;
};
const BinInfo* binary_info(const Token& t, bool stop_at_greater) {
  static const BinInfo table[] = {
      {"||", BinaryOp::LogicalOr, 1}, {"&&", BinaryOp::LogicalAnd, 2},
      {"|", BinaryOp::BitOr, 3},      {"^", BinaryOp::BitXor, 4},
      {"&", BinaryOp::BitAnd, 5},     {"==", BinaryOp::Equal, 6},
      {"!=", BinaryOp::NotEqual, 6},  {"<", BinaryOp::Less, 7},
      {">", BinaryOp::Greater, 7},    {"<=", BinaryOp::LessEq, 7},
      {">=", BinaryOp::GreaterEq, 7}, {"<<", BinaryOp::Shl, 8},
      {">>", BinaryOp::Shr, 8},       {"+", BinaryOp::Add, 9},
      {"-", BinaryOp::Sub, 9},        {"*", BinaryOp::Mul, 10},
      {"/", BinaryOp::Div, 10},       {"%", BinaryOp::Mod, 10}};
  if (t.kind != TokenKind::Punct) return nullptr;
  if (stop_at_greater && (t.text == ">" || t.text == ">>")) return nullptr;
  for (const BinInfo& b : table)
    if (t.text == b.p) return &b;
  return nullptr;
}
}  // namespace

Expr* Parser::parse_binary(int min_prec) {
  Expr* lhs = parse_unary();
  while (lhs) {
    const BinInfo* b = binary_info(peek(), stop_at_greater_);
    if (!b || b->prec <= min_prec) break;
    SourceLoc l = advance().loc;
    Expr* rhs = parse_binary(b->prec);
    if (!rhs) return nullptr;
    lhs = track(ast_.make<BinaryExpr>(l, b->op, lhs, rhs), {lhs, rhs});
  }
  return lhs;
}

Expr* Parser::parse_unary() {
  const Token& t = peek();
  SourceLoc l = t.loc;
  auto unary = [&](UnaryOp op) -> Expr* {
    Nest nest(*this);
    advance();
    Expr* e = parse_unary();
    return e ? track(ast_.make<UnaryExpr>(l, op, e), {e}) : nullptr;
  };
  if (t.is_punct("-")) return unary(UnaryOp::Neg);
  if (t.is_punct("+")) return unary(UnaryOp::Plus);
  if (t.is_punct("!")) return unary(UnaryOp::Not);
  if (t.is_punct("~")) return unary(UnaryOp::BitNot);
  if (t.is_punct("++")) return unary(UnaryOp::PreInc);
  if (t.is_punct("--")) return unary(UnaryOp::PreDec);
  // Cast: '(' [const] type [array] ')' unary. Decided by looking ahead, so that no
  // diagnostic comes from a guess.
  if (t.is_punct("(")) {
    size_t k = 1;
    if (peek(k).is_ident("const")) ++k;
    if (is_type_name(peek(k))) {
      if (peek(k).is_ident("struct")) {
        k += 2;
      } else if (peek(k).is_ident("unsigned")) {
        k += peek(k + 1).is_ident("int") ? 2 : 1;
      } else if (peek(k + 1).is_punct("<")) {
        int depth = 0;
        for (++k; k < 64; ++k) {
          if (peek(k).is_punct("<")) ++depth;
          if (peek(k).is_punct(">") && --depth == 0) break;
          if (peek(k).is(TokenKind::EndOfFile)) break;
        }
        ++k;
      } else {
        ++k;
      }
      while (peek(k).is_punct("[") && peek(k + 2).is_punct("]")) k += 3;
      if (peek(k).is_punct(")")) {
        Nest nest(*this);
        advance();
        parse_storage();
        Type ty;
        if (!parse_type(&ty)) return nullptr;
        parse_array_suffix(&ty);
        if (!expect(")")) return nullptr;
        Expr* e = parse_unary();
        return e ? track(ast_.make<CastExpr>(l, ty, e), {e}) : nullptr;
      }
    }
  }
  return parse_postfix();
}

bool Parser::parse_call_args(std::vector<Expr*>* args) {
  bool saved = stop_at_greater_;
  stop_at_greater_ = false;
  bool ok = true;
  while (!at_end() && !peek().is_punct(")")) {
    Expr* a = peek().is_punct("{") ? parse_init_list() : parse_assign();
    if (!a) {
      ok = false;
      break;
    }
    args->push_back(a);
    if (!accept(",")) break;
  }
  stop_at_greater_ = saved;
  return ok && expect(")");
}

Expr* Parser::parse_postfix() {
  Expr* e = parse_primary();
  while (e) {
    const Token& t = peek();
    if (t.is_punct(".")) {
      SourceLoc l = advance().loc;
      std::string m = expect_ident("a member name");
      if (m.empty()) return nullptr;
      if (peek().is_punct("(")) {  // obj.Method(args)
        advance();
        auto* c = ast_.make<CallExpr>(l, m);
        c->is_method = true;
        c->args.push_back(e);
        if (!parse_call_args(&c->args)) return nullptr;
        e = track_all(c, c->args);
      } else {
        e = track(ast_.make<MemberExpr>(l, e, m), {e});
      }
    } else if (t.is_punct("[")) {
      SourceLoc l = advance().loc;
      bool saved = stop_at_greater_;
      stop_at_greater_ = false;
      Expr* i = parse_expr();
      stop_at_greater_ = saved;
      if (!i || !expect("]")) return nullptr;
      e = track(ast_.make<IndexExpr>(l, e, i), {e, i});
    } else if (t.is_punct("++")) {
      e = track(ast_.make<UnaryExpr>(advance().loc, UnaryOp::PostInc, e), {e});
    } else if (t.is_punct("--")) {
      e = track(ast_.make<UnaryExpr>(advance().loc, UnaryOp::PostDec, e), {e});
    } else {
      break;
    }
  }
  return e;
}

Expr* Parser::parse_primary() {
  const Token& t = peek();
  SourceLoc l = t.loc;
  switch (t.kind) {
    case TokenKind::IntLiteral: {
      auto* lit = ast_.make<LiteralExpr>(l);
      // As in C, a hexadecimal or octal literal that does not fit int is unsigned (fxc:
      // `uint u = 0xfffffffe` compiles at shader model 1-3, cast-to-int.shader_test), while
      // a decimal one stays signed (`uint x = 3000000000` fails, sm1-const-folding).
      bool radix = t.text.size() > 1 && t.text[0] == '0';
      bool is_unsigned =
          t.text.find_first_of("uU") != std::string::npos || (radix && t.int_value > 0x7fffffffu);
      lit->lit_type = Type::scalar_of(is_unsigned ? ScalarKind::Uint : ScalarKind::Int);
      lit->value = double(t.int_value);
      advance();
      return lit;
    }
    case TokenKind::FloatLiteral: {
      auto* lit = ast_.make<LiteralExpr>(l);
      char last = t.text.empty() ? 0 : t.text.back();
      lit->lit_type = Type::scalar_of((last == 'h' || last == 'H') ? ScalarKind::Half : ScalarKind::Float);
      lit->value = t.float_value;
      advance();
      return lit;
    }
    case TokenKind::StringLiteral: {
      auto* lit = ast_.make<LiteralExpr>(l);
      lit->lit_type = Type::object_of(ObjectKind::String);
      lit->text = t.string_value;
      advance();
      // Adjacent string literals concatenate.
      while (peek().kind == TokenKind::StringLiteral) lit->text += advance().string_value;
      return lit;
    }
    case TokenKind::Punct:
      if (t.is_punct("(")) {
        advance();
        bool saved = stop_at_greater_;
        stop_at_greater_ = false;
        Expr* e = parse_expr();
        stop_at_greater_ = saved;
        if (!e || !expect(")")) return nullptr;
        return e;
      }
      if (t.is_punct("{")) return parse_init_list();
      break;
    case TokenKind::Identifier: {
      if (t.is_ident("true") || t.is_ident("false") || t.is_ident("TRUE") || t.is_ident("FALSE")) {
        auto* lit = ast_.make<LiteralExpr>(l);
        lit->lit_type = Type::scalar_of(ScalarKind::Bool);
        lit->value = (t.text == "true" || t.text == "TRUE") ? 1.0 : 0.0;
        advance();
        return lit;
      }
      if (t.is_ident("compile")) return parse_compile();
      if (t.is_ident("CompileShader") && peek(1).is_punct("(")) return parse_compile_shader();
      if (t.is_ident("sampler_state") || t.is_ident("stateblock_state")) {
        diag().error("E2011", l, "'" + t.text + "' is allowed only as the initializer of a variable");
        return parse_sampler_state_value();
      }
      if (t.is_ident("asm")) {
        skip_asm_block(advance().loc);
        auto* lit = ast_.make<LiteralExpr>(l);
        lit->lit_type = Type::scalar_of(ScalarKind::Int);
        return lit;
      }
      if (is_type_name(t) && !t.is_ident("struct")) {
        bool templated = (t.is_ident("vector") || t.is_ident("matrix")) && peek(1).is_punct("<");
        if (peek(1).is_punct("(") || templated) {
          Type ty;
          if (!parse_type(&ty)) return nullptr;
          auto* c = ast_.make<ConstructExpr>(l, ty);
          if (!expect("(") || !parse_call_args(&c->args)) return nullptr;
          return track_all(c, c->args);
        }
        Type ty;
        // Object type names (Texture, ...) may also name variables; other types may not.
        if (!builtin_type(t.text, &ty) || ty.kind != Type::Kind::Object) {
          diag().error("E2002", l, "'" + t.text + "' is a type, not a value");
          advance();
          return nullptr;
        }
      }
      std::string name = advance().text;
      if (peek().is_punct("(")) {
        auto* c = ast_.make<CallExpr>(l, name);
        advance();
        if (!parse_call_args(&c->args)) return nullptr;
        return track_all(c, c->args);
      }
      return ast_.make<IdentExpr>(l, name);
    }
    default:
      break;
  }
  diag().error("E2002", l, "expected an expression" + found());
  return nullptr;
}

}  // namespace fxr::fx::detail
