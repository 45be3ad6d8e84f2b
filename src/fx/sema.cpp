// The checker's declarations, functions and statements: globals with their initializers
// and annotations, overload sets and resolution, recursion, `static const` folding, the
// technique/pass/sampler state blocks and `compile` targets. Expressions are in
// sema_expr.cpp, intrinsics in sema_intrinsics.cpp, folding in sema_const.cpp.
#include "fx/sema.h"

#include <algorithm>
#include <array>
#include <iterator>

#include "fx/sema_impl.h"

namespace fxr::fx {

bool known_profile(const std::string& p) {
  static const std::set<std::string> profiles = {
      "vs_1_0", "vs_1_1", "vs_2_0", "vs_2_a", "vs_2_sw", "vs_3_0", "vs_3_sw", "vs_4_0",
      "vs_4_0_level_9_1", "vs_4_0_level_9_3", "vs_4_1", "vs_5_0", "ps_1_0", "ps_1_1",
      "ps_1_2", "ps_1_3", "ps_1_4", "ps_2_0", "ps_2_a", "ps_2_b", "ps_2_sw", "ps_3_0",
      "ps_3_sw", "ps_4_0", "ps_4_0_level_9_1", "ps_4_0_level_9_3", "ps_4_1", "ps_5_0",
      "gs_4_0", "gs_4_1", "gs_5_0", "hs_5_0", "ds_5_0", "cs_4_0", "cs_4_1", "cs_5_0", "tx_1_0"};
  return profiles.count(p) != 0;
}

namespace detail {

VarDecl* Checker::lookup(const std::string& name) {
  for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
    auto f = it->find(name);
    if (f != it->end()) return f->second;
  }
  return nullptr;
}

void Checker::run() {
  scopes_.emplace_back();
  declare_functions();
  for (VarDecl* g : ast_.globals) declare_global(g);
  check_techniques();
  for (FunctionDecl* f : ast_.functions)
    if (f->body) check_function(f);
  check_recursion();
}

// `static const` and `const` locals whose initializer folds keep their value.
void Checker::fold_variable(VarDecl* v) {
  if (!v->init || !(v->storage & kConst)) return;
  if (v->is_global && !(v->storage & kStatic)) return;  // a uniform: the host may set it
  ConstValue cv, out;
  if (fold(v->init, &cv) && convert_const(cv, v->type, &out)) {
    v->has_const_value = true;
    v->const_value = out.v;
  }
}

namespace {
// `InputPatch<T, N>` / `OutputPatch<T, N>` outside tessellation: a const T[N].
bool is_patch(const Type& t) {
  return t.kind != Type::Kind::Object && (t.spelling == "InputPatch" || t.spelling == "OutputPatch");
}

// The first variable an initializer reads that has no constant value (fxc: a uniform's
// default value is a literal expression, default-values.shader_test), or null.
const VarDecl* reads_variable(const Expr* e) {
  if (!e) return nullptr;
  auto first = [](const std::vector<Expr*>& v) -> const VarDecl* {
    for (const Expr* x : v)
      if (const VarDecl* r = reads_variable(x)) return r;
    return nullptr;
  };
  switch (e->kind) {
    case ExprKind::Ident: {
      const VarDecl* v = static_cast<const IdentExpr*>(e)->var;
      return v && !v->has_const_value ? v : nullptr;
    }
    case ExprKind::Unary: return reads_variable(static_cast<const UnaryExpr*>(e)->operand);
    case ExprKind::Binary: {
      auto* b = static_cast<const BinaryExpr*>(e);
      if (const VarDecl* r = reads_variable(b->lhs)) return r;
      return reads_variable(b->rhs);
    }
    case ExprKind::Ternary: {
      auto* t = static_cast<const TernaryExpr*>(e);
      return first({t->cond, t->then_expr, t->else_expr});
    }
    case ExprKind::Call: return first(static_cast<const CallExpr*>(e)->args);
    case ExprKind::Construct: return first(static_cast<const ConstructExpr*>(e)->args);
    case ExprKind::Cast: return reads_variable(static_cast<const CastExpr*>(e)->operand);
    case ExprKind::Member: return reads_variable(static_cast<const MemberExpr*>(e)->base);
    case ExprKind::Index: {
      auto* i = static_cast<const IndexExpr*>(e);
      if (const VarDecl* r = reads_variable(i->base)) return r;
      return reads_variable(i->index);
    }
    case ExprKind::InitList: {
      auto* l = static_cast<const InitListExpr*>(e);
      return l->is_sampler_state ? nullptr : first(l->items);
    }
    default: return nullptr;
  }
}
}  // namespace

void Checker::declare_global(VarDecl* g) {
  auto& scope = scopes_.front();
  fold_array_sizes(g);
  if (g->type.is_void()) diag().error("E3002", g->loc, "variable '" + g->name + "' cannot be void");
  if (opts_.effect && g->type.kind == Type::Kind::Struct && g->type.strct) {
    for (const FieldDecl& f : g->type.strct->fields)
      if (f.type.kind == Type::Kind::Object && f.type.object != ObjectKind::String) {
        diag().error("E3015", g->loc, "variable '" + g->name + "' of type '" + g->type.str() +
                                          "' holds an object ('" + f.name + "'); effects cannot have such variables");
        break;
      }
  }
  if (g->init) {
    if (!check_initializer(g->init, &g->type, g->implicit_size, true, g->loc)) {
      // Outside effects the dropped value still counts: an object named in a uniform's
      // default value is a variable read (default-values.shader_test: {tex, 4}).
      const VarDecl* read =
          !opts_.effect && !(g->storage & kStatic) ? reads_variable(g->init) : nullptr;
      if (read)
        diag().error("E3019", g->init->loc,
                     "the default value of '" + g->name + "' reads the variable '" + read->name +
                         "'; it must be a constant expression");
      g->init = nullptr;
    }
    // Shader and state objects name other objects (`PixelShader b = a;`); values do not.
    bool value = g->type.kind != Type::Kind::Object;
    const VarDecl* read = g->init && value && !(g->storage & kStatic) ? reads_variable(g->init) : nullptr;
    if (read)
      diag().error("E3019", g->init->loc, "the default value of '" + g->name + "' reads the variable '" + read->name +
                                              "'; it must be a constant expression");
  } else if (g->implicit_size) {
    diag().error("E2006", g->loc, "array '" + g->name + "' has no size and no initializer");
  }
  if (g->has_state_block && !g->init) {
    if (g->type.kind != Type::Kind::Object)
      diag().error("E3002", g->loc, "'" + g->type.str() + "' cannot have a state block");
    check_state_block(g->sampler_states, !opts_.effect);
  } else if (!g->has_state_block && !g->sampler_states.empty()) {
    check_state_block(g->sampler_states, true);  // `float f { ... }`: checked, then ignored
  }
  check_annotations(g->annotations);
  fold_variable(g);
  if (scope.count(g->name)) {
    diag().error("E3011", g->loc, "redefinition of '" + g->name + "'");
    return;
  }
  scope[g->name] = g;
}

// Annotation values see the globals (not other annotations) and must be constants.
void Checker::check_annotations(std::vector<Annotation>& anns) {
  if (anns.empty()) return;
  // Only the global scope is visible: the inner scopes are set aside meanwhile.
  std::vector<std::unordered_map<std::string, VarDecl*>> inner(std::make_move_iterator(scopes_.begin() + 1),
                                                               std::make_move_iterator(scopes_.end()));
  scopes_.resize(1);
  FunctionDecl* fn = current_;
  current_ = nullptr;
  for (Annotation& a : anns) {
    if (!a.value) continue;
    size_t errors = diag().error_count();
    check_initializer(a.value, &a.type, a.implicit_size, true, a.loc);
    if (diag().error_count() != errors) continue;
    if (a.type.is_numeric() || (a.type.array_size && a.type.leaf().is_numeric())) {
      ConstValue cv;
      std::vector<Expr*> leaves;
      flatten_init(a.value, &leaves);
      bool ok = true;
      for (Expr* leaf : leaves) ok = ok && fold(leaf, &cv);
      if (!ok) diag().error("E3019", a.value->loc, "the value of annotation '" + a.name + "' is not a constant");
    } else if (a.type.kind == Type::Kind::Object && a.type.object != ObjectKind::String) {
      diag().error("E3002", a.loc, "annotation '" + a.name + "' must be numeric or a string, not '" + a.type.str() + "'");
    }
  }
  current_ = fn;
  for (auto& sc : inner) scopes_.push_back(std::move(sc));
}

namespace {
bool same_signature(const FunctionDecl* a, const FunctionDecl* b) {
  if (a->params.size() != b->params.size()) return false;
  for (size_t i = 0; i < a->params.size(); ++i) {
    const Type &x = a->params[i]->type, &y = b->params[i]->type;
    if (!x.same_as(y) || (x.is_numeric() && x.scalar != y.scalar)) return false;
    if (x.kind == Type::Kind::Scalar && x.vector1 != y.vector1) return false;  // float, float1
  }
  return true;
}
}  // namespace

void Checker::declare_functions() {
  for (FunctionDecl* f : ast_.functions) {
    auto& set = functions_[f->name];
    for (FunctionDecl* g : set) {
      if (f->body && g->body && same_signature(f, g)) {
        diag().error("E3011", f->loc, "redefinition of function '" + f->name + "'");
        break;
      }
    }
    set.push_back(f);
    for (size_t i = 0; i < f->params.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (f->params[i]->name == f->params[j]->name)
          diag().error("E3011", f->params[i]->loc, "parameter '" + f->params[i]->name + "' is defined twice");
  }
}

void Checker::check_function(FunctionDecl* f) {
  current_ = f;
  returned_value_ = false;
  scopes_.emplace_back();
  bool defaults = false;
  for (VarDecl* p : f->params) {
    if (p->type.is_void()) diag().error("E3002", p->loc, "parameter '" + p->name + "' cannot be void");
    if (is_patch(p->type))
      diag().error("E3002", p->loc, "parameter '" + p->name + "': a " + p->type.spelling + " needs a hull, domain or geometry shader");
    if (p->default_arg) {
      defaults = true;
      FunctionDecl* saved = current_;
      current_ = nullptr;  // defaults are evaluated outside the function
      check_initializer(p->default_arg, &p->type, false, true, p->loc);
      current_ = saved;
    } else if (defaults) {
      diag().error("E3004", p->loc, "parameter '" + p->name + "' follows a parameter with a default value and needs one too");
    }
    scopes_.back()[p->name] = p;
  }
  stmt(f->body);
  if (!f->return_type.is_void() && !returned_value_ && !f->return_type.is_error())
    diag().error("E3010", f->loc, "function '" + f->name + "' must return a value");
  scopes_.pop_back();
  current_ = nullptr;
}

// Calls form a graph; a cycle through any function is recursion (HLSL inlines every call).
void Checker::check_recursion() {
  std::map<const FunctionDecl*, int> state;  // 0 unvisited, 1 on the stack, 2 done
  std::set<std::pair<const FunctionDecl*, const FunctionDecl*>> reported;
  std::function<void(const FunctionDecl*)> visit = [&](const FunctionDecl* f) {
    state[f] = 1;
    for (const auto& [callee, loc] : calls_[f]) {
      if (state[callee] == 1) {
        if (reported.insert({f, callee}).second)
          diag().error("E3008", loc, "recursive call to '" + callee->name + "' (recursion is not allowed)");
      } else if (state[callee] == 0) {
        visit(callee);
      }
    }
    state[f] = 2;
  };
  for (const FunctionDecl* f : ast_.functions)
    if (state[f] == 0) visit(f);
}

void Checker::check_techniques() {
  for (FxGroupDecl* g : ast_.groups) check_annotations(g->annotations);
  for (TechniqueDecl* t : ast_.techniques) {
    check_annotations(t->annotations);
    for (PassDecl* p : t->passes) {
      check_annotations(p->annotations);
      check_state_block(p->states);
    }
  }
}

void Checker::check_state_block(std::vector<StateAssignment*>& states, bool strict) {
  for (StateAssignment* s : states) {
    if (s->is_call) {
      for (Expr* a : s->call_args) check_state_value(a, strict);
    } else if (s->value && !s->is_reference) {
      check_state_value(s->value, strict);
    } else if (s->value) {
      check_state_value(s->value);
    }
  }
}

// State values are typed leniently: undeclared names are enum values (LINEAR, SrcAlpha)
// and other mismatches are the effect builder's to report with the state table.
void Checker::check_state_value(Expr* e, bool strict) {
  if (e->kind == ExprKind::Compile) {
    check_compile(static_cast<CompileExpr*>(e), true);
    e->type = Type::object_of(ObjectKind::PixelShader);
    return;
  }
  if (e->kind == ExprKind::InitList) {
    auto* l = static_cast<InitListExpr*>(e);
    if (l->is_sampler_state) check_state_block(l->sampler_states);
    for (Expr* it : l->items) check_state_value(it, strict);
    return;
  }
  if (e->kind == ExprKind::Call) {
    auto* c = static_cast<CallExpr*>(e);
    bool has_compile = false;
    for (Expr* a : c->args)
      if (a->kind == ExprKind::Compile) has_compile = true;
    if (has_compile) {
      for (Expr* a : c->args) check_state_value(a);
      return;
    }
  }
  bool saved = in_state_value_, saved_strict = strict_state_value_;
  in_state_value_ = true;
  strict_state_value_ = strict;
  if (!strict) ++quiet_;
  expr(e);
  if (!strict) --quiet_;
  in_state_value_ = saved;
  strict_state_value_ = saved_strict;
}

// compile PROFILE fn(args): the arguments bind fn's uniform parameters in order.
void Checker::check_compile(CompileExpr* c, bool in_state_block) {
  if (!known_profile(c->profile))
    diag().error("E3020", c->profile_loc.line ? c->profile_loc : c->loc, "unknown shader profile '" + c->profile + "'");
  if (!c->call) return;
  bool lenient = in_state_block && !opts_.effect;
  bool saved = quiet_unresolved_, saved_state = in_state_value_;
  std::vector<Type> args;
  // Arguments are ordinary expressions (strictly checked in an effect); a shader compile
  // ignores state blocks, so there they are typed quietly.
  quiet_unresolved_ = lenient;
  in_state_value_ = false;
  if (lenient) ++quiet_;
  for (Expr* a : c->call->args) args.push_back(expr(a));
  if (lenient) --quiet_;
  quiet_unresolved_ = saved;
  in_state_value_ = saved_state;
  auto it = functions_.find(c->call->name);
  std::vector<FunctionDecl*> defs;
  if (it != functions_.end())
    for (FunctionDecl* f : it->second)
      if (f->body) defs.push_back(f);
  if (defs.empty()) {
    if (!lenient) diag().error("E3001", c->call->loc, "undeclared shader function '" + c->call->name + "'");
    return;
  }
  FunctionDecl* chosen = nullptr;
  size_t most_uniforms = 0;
  for (FunctionDecl* f : defs) {
    std::vector<VarDecl*> uniforms;
    for (VarDecl* p : f->params)
      if (p->storage & kUniform) uniforms.push_back(p);
    most_uniforms = std::max(most_uniforms, uniforms.size());
    if (args.size() > uniforms.size()) continue;
    bool ok = true;
    for (size_t i = 0; i < args.size(); ++i) {
      bool trunc;
      if (!convertible(args[i], uniforms[i]->type, &trunc)) ok = false;
    }
    if (ok) {
      chosen = f;
      break;
    }
  }
  if (!chosen) {
    if (args.size() > most_uniforms)
      diag().error("E3004", c->call->loc, "'" + c->call->name + "' has " + std::to_string(most_uniforms) +
                                              " uniform parameter(s); " + std::to_string(args.size()) +
                                              " argument(s) given");
    else
      diag().error("E3005", c->call->loc, "the arguments do not match the uniform parameters of '" +
                                              c->call->name + "'");
    return;
  }
  c->call->callee = chosen;
  c->call->type = chosen->return_type;
}

// ---- statements ----------------------------------------------------------------------------
void Checker::declare_local(VarDecl* v) {
  if (is_patch(v->type)) v->storage |= kConst;
  fold_array_sizes(v);
  if (v->type.is_void()) diag().error("E3002", v->loc, "variable '" + v->name + "' cannot be void");
  if (v->init) {
    check_initializer(v->init, &v->type, v->implicit_size, false, v->loc);
  } else if (v->implicit_size) {
    diag().error("E2006", v->loc, "array '" + v->name + "' has no size and no initializer");
  }
  if ((v->storage & kConst) && !v->init && !v->implicit_size)
    diag().error("E3019", v->loc, "the const variable '" + v->name + "' needs an initial value");
  if (is_shader_object(v->type) && v->init == nullptr)
    diag().error("E3013", v->loc, "shader objects cannot be declared inside a function");
  if (!v->has_state_block && !v->sampler_states.empty()) check_state_block(v->sampler_states, true);
  fold_variable(v);
  auto& scope = scopes_.back();
  if (scope.count(v->name)) diag().error("E3011", v->loc, "redefinition of '" + v->name + "'");
  scope[v->name] = v;
}

void Checker::condition(Expr* e, const char* what) {
  Type t = expr(e);
  if (t.is_error()) return;
  if (!t.is_numeric()) {
    diag().error("E3002", e->loc, std::string("the condition of '") + what + "' must be numeric, not '" + t.str() + "'");
  } else if (t.components() != 1) {
    diag().error("E3017", e->loc, std::string("the condition of '") + what + "' must be a scalar, not '" +
                                      t.str() + "' (use all() or any())");
  }
}

// fxc: an attribute given twice, [unroll] with [loop] or [fastopt], [branch] with [flatten]
// are errors (loop.shader_test, conditional.shader_test).
void Checker::check_attributes(const Stmt* s) {
  const auto& a = s->attributes;
  if (a.empty()) return;
  auto has = [&](const char* name) { return std::find(a.begin(), a.end(), name) != a.end(); };
  for (size_t i = 0; i < a.size(); ++i)
    if (std::find(a.begin() + long(i) + 1, a.end(), a[i]) != a.end()) {
      diag().error("E3022", s->loc, "attribute [" + a[i] + "] is given twice");
      return;
    }
  if (has("unroll") && (has("loop") || has("fastopt")))
    diag().error("E3022", s->loc, std::string("[unroll] cannot be combined with [") + (has("loop") ? "loop" : "fastopt") + "]");
  if (has("branch") && has("flatten")) diag().error("E3022", s->loc, "[branch] cannot be combined with [flatten]");
}

void Checker::stmt(Stmt* s) {
  if (!s) return;
  check_attributes(s);
  switch (s->kind) {
    case StmtKind::Block: {
      scopes_.emplace_back();
      for (Stmt* c : static_cast<BlockStmt*>(s)->stmts) stmt(c);
      scopes_.pop_back();
      break;
    }
    case StmtKind::Decl:
      for (VarDecl* v : static_cast<DeclStmt*>(s)->vars) declare_local(v);
      break;
    case StmtKind::ExprStmt: expr(static_cast<ExprStmt*>(s)->expr); break;
    case StmtKind::If: {
      auto* i = static_cast<IfStmt*>(s);
      condition(i->cond, "if");
      stmt(i->then_stmt);
      stmt(i->else_stmt);
      break;
    }
    case StmtKind::For: {
      auto* f = static_cast<ForStmt*>(s);
      scopes_.emplace_back();
      stmt(f->init);
      if (f->cond) condition(f->cond, "for");
      if (f->step) expr(f->step);
      ++loop_depth_;
      stmt(f->body);
      --loop_depth_;
      scopes_.pop_back();
      break;
    }
    case StmtKind::While:
    case StmtKind::DoWhile: {
      auto* w = static_cast<WhileStmt*>(s);
      if (s->kind == StmtKind::While) condition(w->cond, "while");
      ++loop_depth_;
      stmt(w->body);
      --loop_depth_;
      if (s->kind == StmtKind::DoWhile) condition(w->cond, "do-while");
      break;
    }
    case StmtKind::Return: {
      auto* r = static_cast<ReturnStmt*>(s);
      if (!current_) break;
      if (r->value) {
        Type t = expr(r->value);
        returned_value_ = true;
        if (current_->return_type.is_void()) {
          if (!t.is_error() && !t.is_void())
            diag().error("E3002", r->value->loc, "function '" + current_->name + "' returns void; it cannot return a value");
        } else {
          implicit_conversion(r->value, t, current_->return_type, r->value->loc, "the return value");
        }
      } else if (!current_->return_type.is_void()) {
        diag().error("E3010", r->loc, "function '" + current_->name + "' must return a value");
        returned_value_ = true;
      }
      break;
    }
    case StmtKind::Break:
      if (loop_depth_ == 0 && switch_depth_ == 0) diag().error("E3016", s->loc, "'break' outside a loop or switch");
      break;
    case StmtKind::Continue:
      if (loop_depth_ == 0) diag().error("E3016", s->loc, "'continue' outside a loop");
      break;
    case StmtKind::Switch: {
      auto* sw = static_cast<SwitchStmt*>(s);
      Type t = expr(sw->value);
      if (!t.is_error() && (!t.is_numeric() || t.components() != 1))
        diag().error("E3021", sw->value->loc, "a switch value must be a scalar, not '" + t.str() + "'");
      std::set<long long> labels;
      int defaults = 0;
      ++switch_depth_;
      for (SwitchCase& c : sw->cases) {
        if (c.value) {
          expr(c.value);
          long long v;
          if (!fold_int(c.value, &v)) diag().error("E3021", c.value->loc, "a case label must be an integer constant");
          else if (!labels.insert(v).second) diag().error("E3021", c.value->loc, "case " + std::to_string(v) + " appears twice");
        } else if (++defaults == 2) {
          diag().error("E3021", sw->loc, "a switch has more than one 'default'");
        }
        scopes_.emplace_back();
        for (Stmt* x : c.stmts) stmt(x);
        scopes_.pop_back();
      }
      --switch_depth_;
      break;
    }
    default: break;
  }
}

// ---- user function calls -------------------------------------------------------------------
namespace {
// fxc ranks an overload by the conversions its arguments need, counted per kind and compared
// worst kind first (function-overload.shader_test): dropping components, then changing the
// class of the scalars (int, bool, float; and aggregates converted element-wise), narrowing
// the float type (float to half), widening it (half to float), changing the sign (int to
// uint), and last widening a scalar to more components. The amount of narrowing or widening
// does not matter; a vector and a matrix with as many components are one shape.
enum ConversionKind { kDrop, kClass, kTypeNarrow, kTypeWiden, kSign, kWiden, kConversionKinds };
using ConversionCounts = std::array<int, kConversionKinds>;

int float_rank(ScalarKind k) {
  return k == ScalarKind::Half ? 0 : k == ScalarKind::Float ? 1 : 2;
}

// Adds the conversions of passing `from` as `to` to *counts; false when impossible. An
// integer literal is as much int as uint (fxc: func(3) is ambiguous between the two).
bool add_conversion(const Type& from, const Type& to, bool int_literal, ConversionCounts* counts) {
  bool trunc;
  if (from.is_error()) return true;
  if (!convertible(from, to, &trunc)) return false;
  if (from.same_as(to) && !from.is_numeric()) return true;
  if (!from.is_numeric() || !to.is_numeric()) {
    ++(*counts)[kClass];
    return true;
  }
  if (trunc)
    ++(*counts)[kDrop];
  else if (from.components() < to.components())
    ++(*counts)[kWiden];
  ScalarKind a = from.scalar, b = to.scalar;
  if (a == b) return true;
  auto is_float = [](ScalarKind k) {
    return k == ScalarKind::Half || k == ScalarKind::Float || k == ScalarKind::Double;
  };
  auto is_integer = [](ScalarKind k) { return k == ScalarKind::Int || k == ScalarKind::Uint; };
  if (is_float(a) && is_float(b))
    ++(*counts)[float_rank(a) < float_rank(b) ? kTypeWiden : kTypeNarrow];
  else if (is_integer(a) && is_integer(b)) {
    if (!(int_literal && a == ScalarKind::Int)) ++(*counts)[kSign];
  } else {
    ++(*counts)[kClass];
  }
  return true;
}
}  // namespace

Type Checker::call_user(CallExpr* c, bool* no_match) {
  std::vector<Type> args;
  for (Expr* a : c->args) args.push_back(expr(a));
  const auto& set = functions_[c->name];
  FunctionDecl* best = nullptr;
  ConversionCounts best_counts{};
  bool ambiguous = false, count_ok = false;
  for (FunctionDecl* f : set) {
    size_t required = 0;
    for (VarDecl* p : f->params)
      if (!p->default_arg) ++required;
    if (args.size() > f->params.size() || args.size() < required) continue;
    count_ok = true;
    ConversionCounts counts{};
    bool ok = true;
    for (size_t i = 0; i < args.size() && ok; ++i) {
      const Expr* a = c->args[i];
      bool int_literal = a->kind == ExprKind::Literal &&
                         static_cast<const LiteralExpr*>(a)->lit_type.kind == Type::Kind::Scalar &&
                         static_cast<const LiteralExpr*>(a)->lit_type.scalar == ScalarKind::Int;
      ok = add_conversion(args[i], f->params[i]->type, int_literal, &counts);
      // out parameters also convert back to the argument
      if (ok && (f->params[i]->storage & kOut)) {
        bool trunc;
        if (!args[i].is_error() && !convertible(f->params[i]->type, args[i], &trunc)) ok = false;
      }
    }
    if (!ok) continue;
    if (!best || counts < best_counts) {
      best = f;
      best_counts = counts;
      ambiguous = false;
    } else if (counts == best_counts && !same_signature(best, f)) {
      ambiguous = true;
    } else if (counts == best_counts && !best->body && f->body) {
      best = f;  // a prototype and its definition
    }
  }
  for (const Type& t : args)
    if (t.is_error()) return best ? best->return_type : Type::error();
  if (!best && no_match) {
    *no_match = true;
    return Type::error();
  }
  if (!best) {
    std::string list;
    for (const Type& t : args) list += (list.empty() ? "" : ", ") + t.str();
    if (!count_ok)
      diag().error("E3004", c->loc, "no overload of '" + c->name + "' takes " + std::to_string(args.size()) + " argument(s)");
    else
      diag().error("E3005", c->loc, "no overload of '" + c->name + "' matches (" + list + ")");
    return Type::error();
  }
  if (ambiguous) {
    diag().error("E3012", c->loc, "ambiguous call to overloaded function '" + c->name + "'");
    return best->return_type;
  }
  if (!best->body) {
    for (FunctionDecl* f : set)
      if (f->body && same_signature(f, best)) best = f;
    if (!best->body) {
      diag().error("E3001", c->loc, "function '" + c->name + "' is declared but never defined");
      return best->return_type;
    }
  }
  c->callee = best;
  if (current_) calls_[current_].push_back({best, c->loc});
  for (size_t i = 0; i < args.size(); ++i) {
    VarDecl* p = best->params[i];
    if (p->storage & kOut) {
      require_lvalue(c->args[i]);
    } else {
      bool trunc;
      if (convertible(args[i], p->type, &trunc) && trunc)
        diag().warning("W3001", c->args[i]->loc, "implicit truncation of vector type in the argument '" + p->name + "'");
    }
  }
  return best->return_type;
}

}  // namespace detail

void check(Ast& ast, Diagnostics& diags, const CheckOptions& opts) {
  detail::Checker c(ast, diags, opts);
  c.run();
}

void check(Ast& ast, Diagnostics& diags) { check(ast, diags, CheckOptions{}); }

}  // namespace fxr::fx
