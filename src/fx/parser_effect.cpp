// The effect syntax of the parser (d3d9-reference.md §6.1): annotations, techniques and
// passes, fxgroups, state blocks (pass bodies, sampler_state, D3D10 state objects) and
// shader compile targets.
#include <cctype>
#include <set>

#include "fx/parser_impl.h"

namespace fxr::fx::detail {

namespace {

bool iequals(const std::string& a, const char* b) {
  size_t n = 0;
  for (; b[n]; ++n)
    if (n >= a.size() || std::tolower(static_cast<unsigned char>(a[n])) != std::tolower(static_cast<unsigned char>(b[n])))
      return false;
  return n == a.size();
}

// D3D10 pass entries such as SetVertexShader(...) are statements, never values.
bool is_state_setter(const std::string& n) {
  static const std::set<std::string> names = {
      "SetBlendState", "SetDepthStencilState", "SetRasterizerState", "SetVertexShader",
      "SetPixelShader", "SetGeometryShader", "SetHullShader", "SetDomainShader",
      "SetComputeShader"};
  return names.count(n) != 0;
}

}  // namespace

// < type name [= value]; ... >: full typed declarations, several per line (vkd3d
// annotations_list). No storage classes, no type definitions, every one initialised, and
// names unique within one list.
std::vector<Annotation> Parser::parse_annotations() {
  std::vector<Annotation> out;
  if (!accept("<")) return out;
  std::set<std::string> names;
  while (!at_end() && !peek().is_punct(">")) {
    size_t before = pos_;
    if (accept(";")) continue;
    SourceLoc mod_loc = peek().loc;
    uint32_t storage = parse_storage();
    if (storage & ~uint32_t(kConst | kRowMajor | kColumnMajor))
      diag().error("E2012", mod_loc, "an annotation cannot have a storage class");
    Type t;
    if (!parse_type(&t, /*allow_struct_def=*/false)) {
      while (!at_end() && !peek().is_punct(";") && !peek().is_punct(">")) {
        if (peek().is_punct("{")) skip_balanced();
        else advance();
      }
      accept(";");
      if (pos_ == before) advance();
      continue;
    }
    storage |= parse_storage();
    apply_packing(storage, &t);
    bool ok = true;
    do {
      Annotation a;
      a.loc = peek().loc;
      a.type = t;
      a.name = expect_ident("an annotation name");
      if (a.name.empty()) {
        ok = false;
        break;
      }
      parse_array_suffix(&a.type, &a.implicit_size);
      if (accept("=")) {
        bool saved = stop_at_greater_;
        stop_at_greater_ = true;
        a.value = parse_initializer();
        stop_at_greater_ = saved;
        if (!a.value) {
          ok = false;
          break;
        }
      } else {
        diag().error("E2010", a.loc, "annotation '" + a.name + "' has no value");
      }
      if (!names.insert(a.name).second) diag().error("E2007", a.loc, "annotation '" + a.name + "' is defined twice");
      out.push_back(a);
    } while (accept(","));
    if (!ok || !expect(";")) {
      while (!at_end() && !peek().is_punct(";") && !peek().is_punct(">")) {
        if (peek().is_punct("{") || peek().is_punct("(")) skip_balanced();
        else advance();
      }
      accept(";");
    }
    if (pos_ == before) advance();
  }
  expect(">");
  return out;
}

// `technique` in any case; technique10 and technique11 as written.
bool Parser::at_technique_keyword() const {
  const Token& t = peek();
  if (t.kind != TokenKind::Identifier) return false;
  return iequals(t.text, "technique") || t.text == "technique10" || t.text == "technique11";
}

void Parser::parse_technique(const std::string& group) {
  auto* t = ast_.make<TechniqueDecl>();
  t->loc = peek().loc;
  const std::string& kw = advance().text;
  t->keyword = iequals(kw, "technique") ? "technique" : kw;
  t->is_technique10 = t->keyword != "technique";
  t->group = group;
  if (peek().kind == TokenKind::Identifier) t->name = expect_name("a technique name");
  t->annotations = parse_annotations();
  if (!expect("{")) {
    recover();
    return;
  }
  while (!at_end() && !peek().is_punct("}")) {
    if (accept(";")) continue;
    if (!(peek().kind == TokenKind::Identifier && iequals(peek().text, "pass"))) {
      error_here("E2001", "expected 'pass'" + found());
      size_t before = pos_;
      recover();
      if (pos_ == before) advance();
      continue;
    }
    auto* p = ast_.make<PassDecl>();
    p->loc = advance().loc;
    if (peek().kind == TokenKind::Identifier) p->name = expect_name("a pass name");
    p->annotations = parse_annotations();
    p->states = parse_state_block();
    t->passes.push_back(p);
  }
  expect("}");
  accept(";");
  ast_.techniques.push_back(t);
}

// fxgroup Name [<annotations>] { technique10/technique11 ... } (fx_5_0).
void Parser::parse_fxgroup() {
  auto* g = ast_.make<FxGroupDecl>();
  g->loc = advance().loc;
  g->name = expect_name("an fxgroup name");
  g->annotations = parse_annotations();
  ast_.groups.push_back(g);
  if (!expect("{")) {
    recover();
    return;
  }
  int count = 0;
  while (!at_end() && !peek().is_punct("}")) {
    if (accept(";")) continue;
    if (peek().is_ident("technique10") || peek().is_ident("technique11")) {
      parse_technique(g->name);
      ++count;
      continue;
    }
    if (at_technique_keyword()) {
      diag().error("E2014", peek().loc, "an fxgroup may contain only technique10 and technique11");
      // Parsed for its diagnostics, then dropped; a technique that failed early was never added.
      size_t before = ast_.techniques.size();
      parse_technique(g->name);
      if (ast_.techniques.size() > before) ast_.techniques.pop_back();
      ++count;
      continue;
    }
    error_here("E2001", "expected 'technique10' or 'technique11'" + found());
    size_t before = pos_;
    recover();
    if (pos_ == before) advance();
  }
  if (count == 0) diag().error("E2014", g->loc, "fxgroup '" + g->name + "' has no technique");
  expect("}");
  accept(";");
}

std::vector<StateAssignment*> Parser::parse_state_block() {
  Nest nest(*this);
  std::vector<StateAssignment*> out;
  if (!expect("{")) return out;
  while (!at_end() && !peek().is_punct("}")) {
    size_t before = pos_;
    if (StateAssignment* s = parse_state_entry()) out.push_back(s);
    if (pos_ == before) advance();
  }
  expect("}");
  return out;
}

// A declarator's state block, or a list of them: `{ {...}, {...} }` holds exactly one block
// per component of the variable (a sampler element counts one), without a trailing comma
// and without deeper nesting. Only a single block is kept: the entries of a list describe
// D3D10 per-element states that shader model 2/3 ignores.
std::vector<StateAssignment*> Parser::parse_state_blocks(const Type& t) {
  if (!peek(1).is_punct("{")) return parse_state_block();
  Nest nest(*this);
  SourceLoc at = advance().loc;  // '{'
  std::vector<StateAssignment*> first;
  int blocks = 0;
  while (!at_end() && peek().is_punct("{")) {
    if (peek(1).is_punct("{")) {
      diag().error("E2011", peek(1).loc, "state blocks nest one level only");
      skip_balanced();
    } else {
      std::vector<StateAssignment*> b = parse_state_block();
      if (blocks == 0) first = std::move(b);
    }
    ++blocks;
    if (!accept(",")) break;
    if (peek().is_punct("}")) diag().error("E2001", peek().loc, "a list of state blocks cannot end with ','");
  }
  expect("}");
  int elements = t.leaf_count();
  Type e = t.leaf();
  int want = elements * (e.is_numeric() || e.kind == Type::Kind::Struct ? e.components() : 1);
  if (blocks != want)
    diag().error("E2011", at, "a list of " + std::to_string(blocks) + " state block(s) for '" + t.str() + "', which has " +
                                  std::to_string(want) + " component(s)");
  if (blocks == 1) return first;
  return {};
}

// Name[index] = value;  or  SetSomething(args);
StateAssignment* Parser::parse_state_entry() {
  if (accept(";")) return nullptr;
  auto* s = ast_.make<StateAssignment>();
  s->loc = peek().loc;
  s->name = expect_ident("a state name");
  if (s->name.empty()) {
    recover();
    return nullptr;
  }
  if (peek().is_punct("(")) {
    s->is_call = true;
    advance();
    if (!parse_call_args(&s->call_args)) {
      recover();
      return nullptr;
    }
    if (!expect(";")) recover();
    return s;
  }
  if (peek().is_punct("[")) {
    // fxc: an integer literal, not a constant expression (state-block-syntax.shader_test).
    SourceLoc l = advance().loc;
    bool literal = peek().kind == TokenKind::IntLiteral && peek(1).is_punct("]");
    Expr* e = peek().is_punct("]") ? nullptr : parse_expr();
    s->index = literal ? fold_int(e) : -1;
    if (s->index < 0) diag().error("E2015", l, "a state index must be a non-negative integer literal");
    expect("]");
    if (peek().is_punct("[")) {
      diag().error("E2015", peek().loc, "a state takes one index");
      while (peek().is_punct("[")) skip_balanced();
    }
  }
  if (!expect("=")) {
    recover();
    return nullptr;
  }
  if (peek().is_ident("asm")) {
    s->is_asm = true;
    skip_asm_block(advance().loc);
    accept(";");
    return s;
  }
  if (peek().is_punct("<") && peek(1).kind == TokenKind::Identifier) {
    // <Name> or <Array[i]>
    advance();
    bool saved = stop_at_greater_;
    stop_at_greater_ = true;
    s->value = parse_postfix();
    stop_at_greater_ = saved;
    s->is_reference = true;
    expect(">");
  } else {
    s->value = parse_state_value();
  }
  if (!s->value) {
    recover();
    return nullptr;
  }
  if (!expect(";")) recover();
  return s;
}

Expr* Parser::parse_state_value() {
  if (peek().is_ident("compile")) return parse_compile();
  if (peek().is_ident("sampler_state") || peek().is_ident("stateblock_state"))
    return parse_sampler_state_value();
  if (peek().is_punct("{")) return parse_init_list();
  Expr* e = parse_assign();
  if (e && e->kind == ExprKind::Call && is_state_setter(static_cast<CallExpr*>(e)->name))
    diag().error("E2016", e->loc, "'" + static_cast<CallExpr*>(e)->name +
                                      "(...)' sets a state; it is a pass entry, not a value");
  return e;
}

InitListExpr* Parser::parse_sampler_state_value() {
  auto* l = ast_.make<InitListExpr>(advance().loc);  // 'sampler_state'
  l->is_sampler_state = true;
  l->sampler_states = parse_state_block();
  return l;
}

void Parser::skip_asm_block(SourceLoc at) {
  diag().error("E9001", at, "asm shader blocks are not implemented");
  if (peek().is_punct("{")) skip_balanced();
}

Expr* Parser::parse_compile() {
  auto* c = ast_.make<CompileExpr>(advance().loc);  // 'compile'
  c->profile_loc = peek().loc;
  c->profile = expect_ident("a shader profile");
  SourceLoc l = peek().loc;
  std::string fn = expect_ident("a function name");
  auto* call = ast_.make<CallExpr>(l, fn);
  if (fn.empty() || !expect("(") || !parse_call_args(&call->args)) return nullptr;
  c->call = call;
  return set_depth(c, depth_of(track_all(call, call->args)) + 1);
}

// CompileShader(PROFILE, fn(args)) — the D3D10 spelling of `compile`.
Expr* Parser::parse_compile_shader() {
  auto* c = ast_.make<CompileExpr>(advance().loc);  // 'CompileShader'
  if (!expect("(")) return nullptr;
  c->profile_loc = peek().loc;
  c->profile = expect_ident("a shader profile");
  if (!expect(",")) return nullptr;
  SourceLoc l = peek().loc;
  std::string fn = expect_ident("a function name");
  auto* call = ast_.make<CallExpr>(l, fn);
  if (fn.empty() || !expect("(") || !parse_call_args(&call->args)) return nullptr;
  if (!expect(")")) return nullptr;
  c->call = call;
  return set_depth(c, depth_of(track_all(call, call->args)) + 1);
}

}  // namespace fxr::fx::detail
