// Lowering of checked HLSL to SSA scalars (see lower.h for the pass list).
//
// Values are flat vectors of vregs in row-major order (matrix m[r][c] at r * cols + c,
// struct fields in declaration order, array elements in order). Control flow is flattened:
// code under a condition runs with a predicate, and every assignment under a predicate p is
// `new = p ? value : old`; return, break and continue set flags that later code's predicate
// includes. Loops unroll (their bounds fold to constants once uniforms are specialised).
#include "fx/lower.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <unordered_map>

#include "fx/intrinsics.h"
#include "fx/ir.h"
#include "fx/sema.h"

namespace fxr::fx {

using interp::Op;
using Value = std::vector<VReg>;

bool parse_profile(const std::string& s, ShaderProfile* out) {
  std::string l;
  for (char c : s) l += char(std::tolower(static_cast<unsigned char>(c)));
  if (l.size() < 6 || l[2] != '_') return false;
  if (l.rfind("vs", 0) == 0) out->stage = ShaderStage::Vertex;
  else if (l.rfind("ps", 0) == 0) out->stage = ShaderStage::Pixel;
  else return false;
  if (l[3] < '1' || l[3] > '5' || l[4] != '_') return false;
  out->major = l[3] - '0';
  out->minor = (l[5] == 'a' || l[5] == 'b' || l[5] == 'x') ? 1 : l[5] - '0';
  return true;
}

std::string canonical_semantic(const std::string& s) {
  std::string u;
  for (char c : s) u += char(std::toupper(static_cast<unsigned char>(c)));
  if (u == "SV_TARGET") u = "COLOR0";
  else if (u.rfind("SV_TARGET", 0) == 0) u = "COLOR" + u.substr(9);
  else if (u == "SV_POSITION") u = "POSITION0";
  else if (u == "SV_DEPTH") u = "DEPTH0";
  else if (u == "SV_ISFRONTFACE") u = "VFACE0";
  if (u.empty() || !std::isdigit(static_cast<unsigned char>(u.back()))) u += "0";
  return u;
}

namespace {

constexpr int kMaxUnroll = 1024;

struct LValue {
  const VarDecl* var = nullptr;
  std::vector<int> comps;  // indices into the variable's scalars
  bool through_cast = false;  // `(int4) f = v`: the stored value takes the variable's kinds
  // dynamic index: element size and count, index vreg (writes become select chains)
};

class Lowerer {
 public:
  Lowerer(const Ast& ast, const LowerOptions& o, Diagnostics& d) : ast_(ast), opts_(o), diags_(d) {}

  IrBuilder b;
  bool failed = false;

  // ---- values and conversions -----------------------------------------------------------
  VReg k(float v) { return b.constant(v); }
  Value zeros(int n) { return Value(size_t(n), k(0.0f)); }

  void error(const char* code, SourceLoc loc, const std::string& msg) {
    diags_.error(code, loc, msg);
    failed = true;
  }

  // The scalar kind of each of a type's scalars (structs and arrays flattened in order).
  static void scalar_kinds(const Type& t, std::vector<ScalarKind>* out) {
    for (int a = 0; a < t.leaf_count(); ++a) {
      if (t.kind == Type::Kind::Struct && t.strct) {
        for (const FieldDecl& f : t.strct->fields) scalar_kinds(f.type, out);
      } else if (t.kind == Type::Kind::Scalar || t.kind == Type::Kind::Vector || t.kind == Type::Kind::Matrix) {
        out->insert(out->end(), size_t(t.rows) * t.cols, t.scalar);
      }
    }
  }

  // One scalar from kind `from` to kind `to` (int rounding toward zero, bool as != 0).
  VReg convert_scalar(VReg x, ScalarKind from, ScalarKind to) {
    bool from_int = from == ScalarKind::Int || from == ScalarKind::Uint;
    bool from_bool = from == ScalarKind::Bool;
    int64_t e;
    if (to == ScalarKind::Uint && from == ScalarKind::Int && opts_.profile.major < 4 && exact_of(x, &e) && e < 0) {
      error("E5006", b.loc(), "negative constant " + std::to_string(e) + " converted to uint");
      return x;
    }
    if (to == ScalarKind::Bool && !from_bool) return b.emit(Op::sne, x, k(0.0f));
    if ((to == ScalarKind::Int || to == ScalarKind::Uint) && !from_int && !from_bool) return b.emit(Op::trunc, x);
    return x;
  }

  // Converts `v` of type `from` to type `to` (splat, truncation, component-wise kind
  // conversion through structs and arrays).
  Value convert(const Value& v, const Type& from, const Type& to) {
    if (to.kind == Type::Kind::Void || to.is_error()) return v;
    int need = to.total_components();
    Value r;
    bool splat = int(v.size()) == 1 && need != 1;
    if (splat) {
      r.assign(size_t(need), v[0]);
    } else if (from.kind == Type::Kind::Matrix && to.kind == Type::Kind::Matrix &&
               (from.rows != to.rows || from.cols != to.cols)) {
      for (int i = 0; i < to.rows; ++i)
        for (int j = 0; j < to.cols; ++j) r.push_back(v[size_t(i * from.cols + j)]);
    } else {
      r.assign(v.begin(), v.begin() + std::min<size_t>(v.size(), size_t(need)));
      while (int(r.size()) < need) r.push_back(k(0.0f));
    }
    if (from.is_error()) return r;
    std::vector<ScalarKind> fk, tk;
    scalar_kinds(from, &fk);
    scalar_kinds(to, &tk);
    if (fk.empty() || tk.empty()) return r;
    for (size_t i = 0; i < r.size() && i < tk.size(); ++i) {
      ScalarKind f = splat ? fk[0] : (i < fk.size() ? fk[i] : fk.back());
      if (from.kind == Type::Kind::Matrix) f = from.scalar;
      r[i] = convert_scalar(r[i], f, tk[i]);
    }
    return r;
  }

  // ---- variables ----------------------------------------------------------------------------
  std::unordered_map<const VarDecl*, Value> vars_;
  // Object-typed parameters of inlined functions name the argument's variable (samplers
  // passed down to helper functions).
  std::unordered_map<const VarDecl*, std::pair<const VarDecl*, int>> object_alias_;  // var, element
  std::vector<const VarDecl*> samplers_;

  // The global sampler an expression denotes, or null; `*element` gets the array element
  // (sampler arrays are indexed with constants; s[i][j] of sampler s[2][3] is element 3i+j).
  const VarDecl* sampler_of(const Expr* e, int* element = nullptr) {
    if (element) *element = 0;
    if (e->kind == ExprKind::Index) {
      auto* ix = static_cast<const IndexExpr*>(e);
      Value iv = expr(ix->index);
      float c;
      if (iv.empty() || !b.is_constant(iv[0], &c)) return nullptr;
      int sub = 0;
      const VarDecl* v = sampler_of(ix->base, &sub);
      if (element) *element = sub + int(c) * ix->type.leaf_count();
      return v;
    }
    if (e->kind != ExprKind::Ident) return nullptr;
    const VarDecl* v = static_cast<const IdentExpr*>(e)->var;
    auto it = object_alias_.find(v);
    if (it == object_alias_.end()) return v;
    if (element) *element = it->second.second;
    return it->second.first;  // aliases are resolved when bound: no chains
  }
  // Texture slots: a sampler (element), or a texture object (element) combined with one
  // (D3D10 `tex.Sample(sam, uv)` at shader model 2/3 is a sampler of its own).
  std::vector<int> sampler_elements_;
  std::vector<const VarDecl*> sampler_textures_;
  std::vector<int> texture_elements_;
  uint16_t sampler_slot(const VarDecl* v, int element, const VarDecl* tex = nullptr, int tex_element = 0) {
    for (size_t i = 0; i < samplers_.size(); ++i)
      if (samplers_[i] == v && sampler_elements_[i] == element && sampler_textures_[i] == tex &&
          texture_elements_[i] == tex_element)
        return uint16_t(i);
    samplers_.push_back(v);
    sampler_elements_.push_back(element);
    sampler_textures_.push_back(tex);
    texture_elements_.push_back(tex_element);
    return uint16_t(samplers_.size() - 1);
  }

  Value& var_value(const VarDecl* v, SourceLoc loc) {
    auto it = vars_.find(v);
    if (it != vars_.end()) return it->second;
    Value val;
    if (v->is_global) val = global_value(v, loc);
    else val = zeros(v->type.total_components());
    return vars_[v] = val;
  }

  Value global_value(const VarDecl* v, SourceLoc loc) {
    int n = v->type.total_components();
    std::vector<float> f;
    bool is_uniform = !(v->storage & kStatic);
    if (is_uniform && opts_.uniform_inputs) return uniform_input(v);
    if (is_uniform && opts_.uniform_value && opts_.uniform_value(v, &f) && int(f.size()) == n) {
      Value r;
      for (float x : f) r.push_back(k(x));
      return r;
    }
    if (v->init) {
      Value r = init_value(v->init, v->type);
      return r;
    }
    (void)loc;
    return zeros(n);
  }

  // A uniform bound by the caller at run time: one program input per scalar.
  std::vector<UniformRead> uniform_reads_;
  Value uniform_input(const VarDecl* v) {
    Value r;
    for (int c = 0; c < v->type.total_components(); ++c) {
      uniform_reads_.push_back(UniformRead{v, c, int(b.input_count())});
      r.push_back(b.input());
    }
    return r;
  }

  // An initializer: brace lists flatten to scalars; expressions convert.
  Value init_value(const Expr* e, const Type& t) {
    if (e->kind == ExprKind::InitList) {
      Value flat;
      std::vector<ScalarKind> fk, tk;
      flatten_init(e, &flat, &fk);
      int need = t.total_components();
      if (flat.size() == 1 && need > 1) {
        flat.assign(size_t(need), flat[0]);
        fk.assign(size_t(need), fk.empty() ? ScalarKind::Float : fk[0]);
      }
      flat.resize(size_t(need), k(0.0f));
      fk.resize(size_t(need), ScalarKind::Float);
      scalar_kinds(t, &tk);
      for (size_t i = 0; i < flat.size() && i < tk.size(); ++i) flat[i] = convert_scalar(flat[i], fk[i], tk[i]);
      return flat;
    }
    return convert(expr(e), e->type, t);
  }
  void flatten_init(const Expr* e, Value* out, std::vector<ScalarKind>* kinds) {
    if (e->kind == ExprKind::InitList) {
      for (const Expr* it : static_cast<const InitListExpr*>(e)->items) flatten_init(it, out, kinds);
      return;
    }
    Value v = expr(e);
    std::vector<ScalarKind> k;
    scalar_kinds(e->type, &k);
    k.resize(v.size(), k.empty() ? ScalarKind::Float : k.back());
    out->insert(out->end(), v.begin(), v.end());
    kinds->insert(kinds->end(), k.begin(), k.end());
  }

  // ---- predicates ---------------------------------------------------------------------------
  VReg pred_ = 0;  // 0 = always (vreg 0 is constant 0, used as "no predicate")
  bool has_pred_ = false;
  struct Frame {  // a function being inlined
    const FunctionDecl* fn;
    Value ret;
    VReg returned;  // 1.0 when this lane has returned
  };
  std::vector<Frame> frames_;
  struct Loop {
    VReg broken, continued;
  };
  std::vector<Loop> loops_;

  // The predicate under which code runs now, including return/break/continue flags.
  VReg active() {
    VReg p = has_pred_ ? pred_ : k(1.0f);
    if (!frames_.empty()) p = b.emit(Op::land, p, b.emit(Op::lnot, frames_.back().returned));
    if (!loops_.empty()) {
      p = b.emit(Op::land, p, b.emit(Op::lnot, loops_.back().broken));
      p = b.emit(Op::land, p, b.emit(Op::lnot, loops_.back().continued));
    }
    return p;
  }
  bool never_active() {
    float v;
    return b.is_constant(active(), &v) && v == 0.0f;
  }
  // The break and return flags: all 0 on the lanes still running.
  std::vector<VReg> running_flags() const {
    std::vector<VReg> f;
    for (const Frame& fr : frames_) f.push_back(fr.returned);
    for (const Loop& l : loops_) f.push_back(l.broken);
    return f;
  }
  // The same by a case split over the varying conditions (costlier: at loop iterations).
  bool proven_inactive() {
    float v;
    return b.constant_for_all(active(), &v) && v == 0.0f;
  }

  void assign_components(const VarDecl* var, const std::vector<int>& comps, const Value& v,
                         SourceLoc loc) {
    Value& cur = var_value(var, loc);
    VReg p = active();
    for (size_t i = 0; i < comps.size() && i < v.size(); ++i) {
      size_t c = size_t(comps[i]);
      if (c >= cur.size()) continue;
      cur[c] = b.emit(Op::sel, p, v[i], cur[c]);
    }
  }

  // ---- l-values -----------------------------------------------------------------------------
  // Resolves an assignable expression to a variable and component list. Dynamic indices
  // are handled by the caller (assign) through select chains.
  bool lvalue(const Expr* e, LValue* out, VReg* dyn_index, int* dyn_stride, int* dyn_count) {
    switch (e->kind) {
      case ExprKind::Ident: {
        auto* id = static_cast<const IdentExpr*>(e);
        // Unresolved: a state value typed quietly (the checker's lenient mode) that assigns.
        if (!id->var) {
          error("E5007", e->loc, "'" + id->name + "' is not a variable that can be assigned");
          return false;
        }
        out->var = id->var;
        out->comps.clear();
        for (int i = 0; i < id->var->type.total_components(); ++i) out->comps.push_back(i);
        return true;
      }
      case ExprKind::Member: {
        auto* m = static_cast<const MemberExpr*>(e);
        if (!lvalue(m->base, out, dyn_index, dyn_stride, dyn_count)) return false;
        std::vector<int> sub;
        if (m->field >= 0) {
          int off = field_offset(m->base->type, m->field);
          int n = m->base->type.strct->fields[size_t(m->field)].type.total_components();
          for (int i = 0; i < n; ++i) sub.push_back(out->comps[size_t(off + i)]);
        } else {
          for (int c : m->components) sub.push_back(out->comps[size_t(c)]);
        }
        out->comps = sub;
        return true;
      }
      case ExprKind::Index: {
        auto* ix = static_cast<const IndexExpr*>(e);
        if (!lvalue(ix->base, out, dyn_index, dyn_stride, dyn_count)) return false;
        int stride = element_size(ix->base->type);
        int count = int(out->comps.size()) / std::max(stride, 1);
        Value iv = expr(ix->index);
        float c;
        if (b.is_constant(iv[0], &c)) {
          int i = int(c);
          if (i < 0 || i >= count) {
            error("E3007", ix->loc, "index " + std::to_string(i) + " is out of bounds");
            return false;
          }
          out->comps = std::vector<int>(out->comps.begin() + i * stride,
                                        out->comps.begin() + (i + 1) * stride);
          return true;
        }
        if (!ix->base->type.array_size) {
          // fxc: a vector or matrix is not addressable by a run-time index when written
          // (vector-indexing.shader_test).
          error("E5010", ix->loc, "a vector or matrix element written through a run-time index needs shader model 6");
          return false;
        }
        if (*dyn_stride) {
          error("E9002", ix->loc, "more than one dynamic index in an assignment is not implemented");
          return false;
        }
        *dyn_index = iv[0];
        *dyn_stride = stride;
        *dyn_count = count;
        // From here on the components are element 0's: later members and constant
        // subscripts (a[i][1], s[i].f) select within it; element i is the same selection
        // `stride` components further (an array's elements are contiguous).
        out->comps.resize(size_t(stride));
        return true;
      }
      case ExprKind::Cast: {
        // Same component count (checked by sema): the cast's components are the operand's.
        auto* c = static_cast<const CastExpr*>(e);
        if (!lvalue(c->operand, out, dyn_index, dyn_stride, dyn_count)) return false;
        out->through_cast = true;
        return true;
      }
      default:
        error("E3003", e->loc, "expression is not an l-value");
        return false;
    }
  }

  void assign(const Expr* target, const Value& v, SourceLoc loc) {
    LValue lv;
    VReg dyn = 0;
    int stride = 0, count = 0;
    if (!lvalue(target, &lv, &dyn, &stride, &count)) return;
    if (lv.through_cast) return assign(lv, dyn, stride, count, store_kinds(lv, target->type, v), loc);
    assign(lv, dyn, stride, count, v, loc);
  }

  // The value `v` (of the cast l-value's type `t`) converted to the kinds of the variable's
  // components it is stored into.
  Value store_kinds(const LValue& lv, const Type& t, const Value& v) {
    std::vector<ScalarKind> from, to;
    scalar_kinds(t, &from);
    scalar_kinds(lv.var->type, &to);
    Value r = v;
    for (size_t i = 0; i < r.size() && i < from.size() && i < lv.comps.size(); ++i) {
      size_t c = size_t(lv.comps[i]);
      if (c < to.size()) r[i] = convert_scalar(r[i], from[i], to[c]);
    }
    return r;
  }

  void assign(const LValue& lv, VReg dyn, int stride, int count, const Value& v, SourceLoc loc) {
    if (!stride) {
      assign_components(lv.var, lv.comps, v, loc);
      return;
    }
    // element i of the indexed range gets the value where index == i
    VReg saved = pred_;
    bool saved_has = has_pred_;
    for (int i = 0; i < count; ++i) {
      VReg hit = b.emit(Op::seq, dyn, k(float(i)));
      pred_ = has_pred_ ? b.emit(Op::land, saved, hit) : hit;
      has_pred_ = true;
      std::vector<int> comps = lv.comps;
      for (int& c : comps) c += i * stride;
      assign_components(lv.var, comps, v, loc);
      pred_ = saved;
      has_pred_ = saved_has;
    }
  }

  static int field_offset(const Type& st, int field) {
    int off = 0;
    for (int i = 0; i < field; ++i) off += st.strct->fields[size_t(i)].type.total_components();
    return off;
  }
  static int element_size(const Type& t) {
    if (t.array_size) return t.element().total_components();
    if (t.kind == Type::Kind::Matrix) return t.cols;
    return 1;
  }

  // ---- expressions ----------------------------------------------------------------------------
  Value expr(const Expr* e) {
    SourceLoc saved = b.loc();
    b.set_loc(e->loc);
    Value v = expr_inner(e);
    b.set_loc(saved);
    if (v.empty() && e->type.total_components() > 0) v = zeros(e->type.total_components());
    return v;
  }

  // Can `v` feed an operation over n components (one scalar for all, or one each)? Only not
  // after an error in a quietly typed expression (an unresolved name in a state value).
  static bool broadcastable(const Value& v, size_t n) { return v.size() == 1 || v.size() >= n; }

  Value componentwise(Op op, const Value& a, const Value& c) {
    size_t n = std::max(a.size(), c.size());
    if (!broadcastable(a, n) || !broadcastable(c, n)) return {};
    Value r;
    for (size_t i = 0; i < n; ++i) r.push_back(b.emit(op, a[a.size() == 1 ? 0 : i], c[c.size() == 1 ? 0 : i]));
    return r;
  }
  Value map1(Op op, const Value& a) {
    Value r;
    for (VReg x : a) r.push_back(b.emit(op, x));
    return r;
  }
  // Converts an operand to the operation's shape and kind.
  Value operand(const Expr* e, const Type& t) {
    Value v = expr(e);
    Type tt = t;
    if (e->type.kind == Type::Kind::Scalar) return convert(v, e->type, Type::scalar_of(tt.scalar));
    return convert(v, e->type, tt);
  }

  VReg dot(const Value& a, const Value& c, size_t n) {
    VReg s = b.emit(Op::mul, a[0], c[0]);
    for (size_t i = 1; i < n; ++i) s = b.emit(Op::mad, a[i], c[i], s);
    return s;
  }

  Value expr_inner(const Expr* e) {
    switch (e->kind) {
      case ExprKind::Literal: {
        auto* l = static_cast<const LiteralExpr*>(e);
        if (l->lit_type.kind == Type::Kind::Object) return {};
        // Integer literals are 32-bit: 3000000000 is -1294967296, -1u is 4294967295.
        if (l->lit_type.scalar == ScalarKind::Int)
          return {exact(int64_t(int32_t(uint32_t(int64_t(l->value)))))};
        if (l->lit_type.scalar == ScalarKind::Uint) return {exact(int64_t(uint32_t(int64_t(l->value))))};
        return {k(float(l->value))};
      }
      case ExprKind::Ident: {
        auto* id = static_cast<const IdentExpr*>(e);
        if (!id->var) return {};
        return var_value(id->var, e->loc);
      }
      case ExprKind::Unary: return unary(static_cast<const UnaryExpr*>(e));
      case ExprKind::Binary: return binary(static_cast<const BinaryExpr*>(e));
      case ExprKind::Assign: {
        auto* a = static_cast<const AssignExpr*>(e);
        Value v;
        if (a->compound) {
          Value cur = expr(a->target);
          Value rhs = convert(expr(a->value), a->value->type, a->target->type);
          v = arith(a->op, cur, rhs, a->target->type, a->loc);
        } else {
          v = a->value->kind == ExprKind::InitList ? init_value(a->value, a->target->type)
                                                   : convert(expr(a->value), a->value->type, a->target->type);
        }
        assign(a->target, v, a->loc);
        return v;
      }
      case ExprKind::Ternary: {
        auto* t = static_cast<const TernaryExpr*>(e);
        Value c = convert(expr(t->cond), t->cond->type, Type::scalar_of(ScalarKind::Bool));
        Value x = convert(expr(t->then_expr), t->then_expr->type, e->type);
        Value y = convert(expr(t->else_expr), t->else_expr->type, e->type);
        Value r;
        if (!broadcastable(c, x.size()) || y.size() < x.size()) return r;
        for (size_t i = 0; i < x.size(); ++i) r.push_back(b.emit(Op::sel, c[c.size() == 1 ? 0 : i], x[i], y[i]));
        return r;
      }
      case ExprKind::Call: return call(static_cast<const CallExpr*>(e));
      case ExprKind::Construct: {
        auto* c = static_cast<const ConstructExpr*>(e);
        Value r;
        for (const Expr* a : c->args) {
          Value v = expr(a);
          Type st = a->type;
          st = Type::scalar_of(st.scalar);
          for (VReg x : v) {
            Value one = convert({x}, st, Type::scalar_of(c->target.scalar));
            r.push_back(one[0]);
          }
        }
        int need = c->target.total_components();
        if (r.size() == 1 && need > 1) r.assign(size_t(need), r[0]);
        r.resize(size_t(need), k(0.0f));
        return r;
      }
      case ExprKind::Cast: {
        auto* c = static_cast<const CastExpr*>(e);
        return convert(expr(c->operand), c->operand->type, c->target);
      }
      case ExprKind::Member: {
        auto* m = static_cast<const MemberExpr*>(e);
        Value base = expr(m->base);
        Value r;
        if (m->field >= 0) {
          int off = field_offset(m->base->type, m->field);
          int n = m->base->type.strct->fields[size_t(m->field)].type.total_components();
          r.assign(base.begin() + off, base.begin() + off + n);
        } else {
          for (int c : m->components) r.push_back(base[size_t(c)]);
        }
        return r;
      }
      case ExprKind::Index: {
        auto* ix = static_cast<const IndexExpr*>(e);
        Value iv = expr(ix->index);  // fxc evaluates the index first (side-effects.shader_test)
        Value base = expr(ix->base);
        int stride = element_size(ix->base->type);
        int count = int(base.size()) / std::max(stride, 1);
        float c;
        if (b.is_constant(iv[0], &c)) {
          int i = int(c);
          if (i < 0 || i >= count) {
            error("E3007", ix->loc, "index " + std::to_string(i) + " is out of bounds");
            return zeros(stride);
          }
          return Value(base.begin() + i * stride, base.begin() + (i + 1) * stride);
        }
        // dynamic: select chain (out-of-range reads give element 0, as clamping hardware does
        // not define them)
        Value r(base.begin(), base.begin() + stride);
        for (int i = 1; i < count; ++i) {
          VReg hit = b.emit(Op::seq, iv[0], k(float(i)));
          for (int j = 0; j < stride; ++j) r[size_t(j)] = b.emit(Op::sel, hit, base[size_t(i * stride + j)], r[size_t(j)]);
        }
        return r;
      }
      case ExprKind::InitList: {
        Value flat;
        std::vector<ScalarKind> kinds;
        flatten_init(e, &flat, &kinds);
        return flat;
      }
      case ExprKind::Compile: return {};
    }
    return {};
  }

  Value unary(const UnaryExpr* u) {
    switch (u->op) {
      case UnaryOp::Plus: return expr(u->operand);
      case UnaryOp::Neg: {
        // fxc folds int negation in float (arithmetic-int.shader_test: -(-16782201) is
        // 16782200); uint negation wraps.
        // A negated integer literal is one literal (-2147483648 is INT_MIN, not a negation).
        if (u->operand->kind == ExprKind::Literal) {
          auto* l = static_cast<const LiteralExpr*>(u->operand);
          if (l->lit_type.kind == Type::Kind::Scalar && l->lit_type.scalar == ScalarKind::Int)
            return {exact(int64_t(int32_t(uint32_t(-int64_t(l->value)))))};
        }
        Value v = expr(u->operand);
        if (u->operand->type.scalar == ScalarKind::Uint) {
          Value r;
          for (VReg x : v) {
            int64_t e;
            r.push_back(exact_of(x, &e) ? exact(int64_t(uint32_t(-e))) : b.emit(Op::neg, x));
          }
          return r;
        }
        return map1(Op::neg, v);
      }
      case UnaryOp::Not: {
        Value v = expr(u->operand);
        return map1(Op::lnot, v);
      }
      case UnaryOp::BitNot:
        error("E9002", u->loc, "bitwise operators are not available in shader model 2/3");
        return expr(u->operand);
      case UnaryOp::PreInc: case UnaryOp::PreDec: case UnaryOp::PostInc: case UnaryOp::PostDec: {
        Value old = expr(u->operand);
        bool inc = u->op == UnaryOp::PreInc || u->op == UnaryOp::PostInc;
        Value nv;
        for (VReg x : old) nv.push_back(b.emit(inc ? Op::add : Op::sub, x, k(1.0f)));
        assign(u->operand, nv, u->loc);
        return (u->op == UnaryOp::PreInc || u->op == UnaryOp::PreDec) ? nv : old;
      }
    }
    return {};
  }

  // Constant integers fold exactly (shader models 1-3 keep ints in float registers, but fxc
  // folds int and uint arithmetic first): uint wraps modulo 2^32, int saturates to 32 bits
  // (sm1-const-folding.shader_test, native). Exact values ride on constant vregs.
  std::unordered_map<VReg, int64_t> exact_;
  VReg exact(int64_t v) {
    float f = float(v);
    VReg r = int64_t(f) == v ? k(f) : b.distinct_constant(f);
    exact_[r] = v;
    return r;
  }
  bool exact_of(VReg r, int64_t* v) {
    if (auto it = exact_.find(r); it != exact_.end()) {
      *v = it->second;
      return true;
    }
    float f;
    if (!b.is_constant(r, &f) || !(std::fabs(f) < 9007199254740992.0f) || f != std::trunc(f)) return false;
    *v = int64_t(f);
    return true;
  }
  bool fold_int(BinaryOp op, bool is_uint, VReg x, VReg y, VReg* out) {
    int64_t a, c;
    if (!exact_of(x, &a) || !exact_of(y, &c)) return false;
    int64_t r;
    switch (op) {
      case BinaryOp::Add: r = a + c; break;
      case BinaryOp::Sub: r = a - c; break;
      case BinaryOp::Mul: r = a * c; break;
      case BinaryOp::Div:
        if (c == 0) return false;
        r = is_uint ? int64_t(uint64_t(uint32_t(a)) / uint64_t(uint32_t(c))) : a / c;
        break;
      case BinaryOp::Mod:
        if (c == 0) return false;
        r = is_uint ? int64_t(uint64_t(uint32_t(a)) % uint64_t(uint32_t(c))) : a % c;
        break;
      default: return false;
    }
    if (is_uint) r = int64_t(uint32_t(r));
    else r = std::clamp<int64_t>(r, INT32_MIN, INT32_MAX);
    *out = exact(r);
    return true;
  }

  Value arith(BinaryOp op, const Value& x, const Value& y, const Type& t, SourceLoc loc) {
    bool is_int = t.scalar == ScalarKind::Int || t.scalar == ScalarKind::Uint;
    if ((op == BinaryOp::Div || op == BinaryOp::Mod) && opts_.division_by_zero_is_error) {
      for (VReg d : y) {
        float v;
        if (b.is_constant(d, &v) && v == 0.0f) {
          error("E5005", loc, "division by zero in a constant expression");
          return x;
        }
      }
    }
    if (is_int && x.size() && y.size()) {
      size_t n = std::max(x.size(), y.size());
      Value r;
      for (size_t i = 0; i < n; ++i) {
        VReg f;
        if (!fold_int(op, t.scalar == ScalarKind::Uint, x[x.size() == 1 ? 0 : i], y[y.size() == 1 ? 0 : i], &f)) break;
        r.push_back(f);
      }
      if (r.size() == n) return r;
    }
    switch (op) {
      case BinaryOp::Add: return componentwise(Op::add, x, y);
      case BinaryOp::Sub: return componentwise(Op::sub, x, y);
      case BinaryOp::Mul: return componentwise(Op::mul, x, y);
      case BinaryOp::Div: {
        Value q = componentwise(Op::div, x, y);
        return is_int ? map1(Op::trunc, q) : q;
      }
      case BinaryOp::Mod: {
        // HLSL %: x - y * trunc(x / y), the sign of x
        Value q = map1(Op::trunc, componentwise(Op::div, x, y));
        return componentwise(Op::sub, x, componentwise(Op::mul, y, q));
      }
      default: return x;
    }
  }

  Value binary(const BinaryExpr* e) {
    if (e->op == BinaryOp::Comma) {
      expr(e->lhs);
      return expr(e->rhs);
    }
    bool trunc;
    Type t = arithmetic_result(e->lhs->type, e->rhs->type, &trunc);
    Type ot = t;  // operand type
    if (e->op >= BinaryOp::Less && e->op <= BinaryOp::NotEqual) ot.scalar = promote_for_compare(e);
    Value x = operand(e->lhs, ot), y = operand(e->rhs, ot);
    switch (e->op) {
      case BinaryOp::Add: case BinaryOp::Sub: case BinaryOp::Mul: case BinaryOp::Div:
      case BinaryOp::Mod:
        return arith(e->op, x, y, t, e->loc);
      case BinaryOp::Less: return componentwise(Op::slt, x, y);
      case BinaryOp::Greater: return componentwise(Op::slt, y, x);
      case BinaryOp::LessEq: return componentwise(Op::sge, y, x);
      case BinaryOp::GreaterEq: return componentwise(Op::sge, x, y);
      case BinaryOp::Equal: return equality(Op::seq, x, y);
      case BinaryOp::NotEqual: return equality(Op::sne, x, y);
      case BinaryOp::LogicalAnd: return componentwise(Op::land, x, y);
      case BinaryOp::LogicalOr: return componentwise(Op::lor, x, y);
      default:
        error("E9002", e->loc, "bitwise operators are not available in shader model 2/3");
        return x;
    }
  }
  // == and !=. ps_2_0 has no compare-for-equality: fxc tests (a - b)^2 against 0 with cmp, so
  // differences whose square underflows compare equal (float-comparison.shader_test, native).
  Value equality(Op op, const Value& x, const Value& y) {
    if (opts_.profile.stage != ShaderStage::Pixel || opts_.profile.major != 2) return componentwise(op, x, y);
    Value d = componentwise(Op::sub, x, y);
    return componentwise(op, componentwise(Op::mul, d, d), {k(0.0f)});
  }
  ScalarKind promote_for_compare(const BinaryExpr* e) {
    ScalarKind a = e->lhs->type.scalar, c = e->rhs->type.scalar;
    return int(a) > int(c) ? a : c;
  }

  // ---- calls ------------------------------------------------------------------------------
  Value call(const CallExpr* c) {
    if (c->is_method) return method(c);
    if (c->callee) return inline_call(c->callee, c->args, c->loc);
    if (c->intrinsic < 0) return {};
    return intrinsic(c, Intrinsic(c->intrinsic));
  }

  Value inline_call(const FunctionDecl* f, const std::vector<Expr*>& args, SourceLoc loc) {
    for (const Frame& fr : frames_)
      if (fr.fn == f) {
        error("E3008", loc, "recursive call to '" + f->name + "'");
        return zeros(f->return_type.total_components());
      }
    if (frames_.size() > 64) {
      error("E3008", loc, "call depth over 64");
      return {};
    }
    // Evaluate arguments in the caller's context first.
    std::vector<Value> argv;
    for (size_t i = 0; i < f->params.size(); ++i) {
      const VarDecl* p = f->params[i];
      if (i < args.size() && p->type.kind == Type::Kind::Object) {
        int element = 0;
        if (const VarDecl* target = sampler_of(args[i], &element)) object_alias_[p] = {target, element};
        argv.push_back({});
        continue;
      }
      if (i < args.size()) {
        argv.push_back(convert(expr(args[i]), args[i]->type, p->type));
      } else if (p->default_arg) {
        argv.push_back(convert(expr(p->default_arg), p->default_arg->type, p->type));
      } else {
        argv.push_back(zeros(p->type.total_components()));
      }
    }
    // Parameters are fresh bindings (an inlined function sees copies).
    std::vector<std::pair<const VarDecl*, Value>> saved;
    for (size_t i = 0; i < f->params.size(); ++i) {
      const VarDecl* p = f->params[i];
      auto it = vars_.find(p);
      if (it != vars_.end()) saved.emplace_back(p, it->second);
      vars_[p] = (p->storage & kOut) && !(p->storage & kIn) ? zeros(p->type.total_components()) : argv[i];
    }
    // The callee runs with the caller's predicate but its own return flag and no loop.
    std::vector<Loop> saved_loops;
    saved_loops.swap(loops_);
    VReg entry_pred = active();
    VReg sp = pred_;
    bool sh = has_pred_;
    pred_ = entry_pred;
    has_pred_ = true;
    frames_.push_back(Frame{f, zeros(f->return_type.total_components()), k(0.0f)});
    stmt(f->body);
    Value ret = frames_.back().ret;
    frames_.pop_back();
    pred_ = sp;
    has_pred_ = sh;
    loops_.swap(saved_loops);
    for (size_t i = 0; i < f->params.size() && i < args.size(); ++i) {
      const VarDecl* p = f->params[i];
      if (p->storage & kOut) {
        Value v = convert(vars_[p], p->type, args[i]->type);
        assign(args[i], v, loc);
      }
    }
    for (auto& [p, v] : saved) vars_[p] = v;
    return ret;
  }

  Value intrinsic(const CallExpr* c, Intrinsic id);  // lower_intrinsics.inc
  Value texture(const CallExpr* c, Intrinsic id);    // lower_intrinsics.inc
  Value method(const CallExpr* c);                   // lower_intrinsics.inc
  Value load(const CallExpr* c, const VarDecl* tex, int tex_element);  // lower_intrinsics.inc
  Value sample(TexIr t, int ncoord, const Value& coord, const Value* gx, const Value* gy, SourceLoc loc,
               const std::string& name);

  // ---- statements -------------------------------------------------------------------------
  void stmt(const Stmt* s);

  // ---- entry -------------------------------------------------------------------------------
  bool run(const FunctionDecl* entry, LoweredShader* out);

 private:
  const Ast& ast_;
  const LowerOptions& opts_;
  Diagnostics& diags_;
  friend struct IntrinsicLowering;

  void bind_inputs(const FunctionDecl* entry, LoweredShader* out);
  void collect_outputs(const FunctionDecl* entry, std::vector<std::pair<std::string, Value>>* outs,
                       const Value& ret);
  struct IoEntry {
    std::string semantic;
    std::vector<int> comps;  // indices into the parameter's (or return value's) scalars
  };
  void io_entries(const Type& t, const std::string& semantic, SourceLoc loc, int base,
                  std::vector<IoEntry>* out);
};

}  // namespace

// Defined in lower_stmt.cpp / lower_intrinsics.cpp through this internal header pattern:
// to keep one translation unit (the Lowerer is local), the rest is included here.
#include "fx/lower_stmt.inc"
#include "fx/lower_intrinsics.inc"

}  // namespace fxr::fx
