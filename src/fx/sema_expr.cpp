// The checker's expressions (d3d9-reference.md §5.1–§5.4): implicit and explicit
// conversions, operator result types, swizzles and write masks, matrix members, subscripts,
// constructors and initializers.
#include <algorithm>
#include <cstring>

#include "fx/sema_impl.h"

namespace fxr::fx {

namespace detail {

bool is_sampler(const Type& t) {
  return t.kind == Type::Kind::Object && !t.array_size && t.object >= ObjectKind::Sampler &&
         t.object <= ObjectKind::SamplerCube;
}
bool is_texture(const Type& t) {
  return t.kind == Type::Kind::Object && !t.array_size && t.object >= ObjectKind::Texture &&
         t.object <= ObjectKind::TextureCube;
}
bool is_shader_object(const Type& t) {
  if (t.kind != Type::Kind::Object) return false;
  switch (t.object) {
    case ObjectKind::VertexShader: case ObjectKind::PixelShader: case ObjectKind::GeometryShader:
    case ObjectKind::HullShader: case ObjectKind::DomainShader: case ObjectKind::ComputeShader:
      return true;
    default: return false;
  }
}

// bool op bool -> int; double beats float; float or half -> float; uint beats int
// (vkd3d expr_common_base_type).
ScalarKind common_base(ScalarKind a, ScalarKind b) {
  if (a == b) return a == ScalarKind::Bool ? ScalarKind::Int : a;
  if (a == ScalarKind::Double || b == ScalarKind::Double) return ScalarKind::Double;
  if (a == ScalarKind::Float || b == ScalarKind::Float || a == ScalarKind::Half || b == ScalarKind::Half)
    return ScalarKind::Float;
  if (a == ScalarKind::Uint || b == ScalarKind::Uint) return ScalarKind::Uint;
  return ScalarKind::Int;
}

namespace {
bool is_scalarish(const Type& t) {  // scalar, float1, float1x1
  return t.is_numeric() && t.components() == 1;
}
bool is_row_or_column(const Type& t) {  // a vector, or a 1xN / Nx1 matrix
  return t.kind == Type::Kind::Vector || (t.kind == Type::Kind::Matrix && (t.rows == 1 || t.cols == 1));
}
bool objects_convertible(const Type& from, const Type& to) {
  if (from.kind != Type::Kind::Object || to.kind != Type::Kind::Object) return false;
  if (from.object == ObjectKind::None || to.object == ObjectKind::None) return true;  // NULL
  if (from.object == to.object) return true;
  bool ts = from.object >= ObjectKind::Sampler && from.object <= ObjectKind::SamplerCube &&
            to.object >= ObjectKind::Sampler && to.object <= ObjectKind::SamplerCube &&
            (from.object == ObjectKind::Sampler || to.object == ObjectKind::Sampler);
  bool tt = from.object >= ObjectKind::Texture && from.object <= ObjectKind::TextureCube &&
            to.object >= ObjectKind::Texture && to.object <= ObjectKind::TextureCube &&
            (from.object == ObjectKind::Texture || to.object == ObjectKind::Texture);
  return ts || tt;
}
}  // namespace

bool flat_slots(const Type& t, std::vector<FlatSlot>* out) {
  Type leaf = t.leaf();
  for (int a = 0; a < t.leaf_count(); ++a) {
    if (leaf.kind == Type::Kind::Struct && leaf.strct) {
      for (const FieldDecl& f : leaf.strct->fields)
        if (!flat_slots(f.type, out)) return false;
    } else if (leaf.is_numeric()) {
      out->insert(out->end(), size_t(leaf.components()),
                  FlatSlot{false, leaf.scalar, ObjectKind::None});
    } else if (leaf.kind == Type::Kind::Object) {
      out->push_back(FlatSlot{true, ScalarKind::Float, leaf.object});
    } else {
      return false;
    }
  }
  return true;
}

bool flat_kinds(const Type& t, std::vector<ScalarKind>* out) {
  std::vector<FlatSlot> slots;
  if (!flat_slots(t, &slots)) return false;
  for (const FlatSlot& s : slots) {
    if (s.object) return false;
    out->push_back(s.scalar);
  }
  return true;
}

bool slots_match(const FlatSlot& a, const FlatSlot& b, bool kinds) {
  if (a.object != b.object) return false;
  if (a.object) return objects_convertible(Type::object_of(a.obj), Type::object_of(b.obj));
  return !kinds || a.scalar == b.scalar;
}

namespace {
// fxc (shader model 1-5): arrays and structs convert implicitly into one another when their
// flattened components match one for one in number and kind, objects at the same places
// (cast-componentwise-equal.shader_test: float[4] to struct {float3; float;}, but not int[4]
// to float[4]; struct {int2; Texture2D; float;} to struct {int[2]; Texture2D; float;}).
bool aggregates_match(const Type& from, const Type& to) {
  std::vector<FlatSlot> a, b;
  if (!flat_slots(from, &a) || !flat_slots(to, &b) || a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!slots_match(a[i], b[i], true)) return false;
  return true;
}
}  // namespace

bool convertible(const Type& from, const Type& to, bool* trunc) {
  *trunc = false;
  if (from.is_error() || to.is_error()) return true;
  if (from.is_void() || to.is_void()) return false;
  bool from_aggregate = from.array_size || from.kind == Type::Kind::Struct,
       to_aggregate = to.array_size || to.kind == Type::Kind::Struct;
  if (from_aggregate && to_aggregate && aggregates_match(from, to)) return true;
  if (from.array_size || to.array_size) {
    if (from.array_size != to.array_size || from.inner_dims != to.inner_dims) return false;
    if (from.kind == Type::Kind::Object || to.kind == Type::Kind::Object)
      return objects_convertible(from.leaf(), to.leaf());
    if (from.kind == Type::Kind::Struct || to.kind == Type::Kind::Struct)
      return from.kind == to.kind && from.strct == to.strct;
    return from.leaf().components() == to.leaf().components() && from.scalar == to.scalar;
  }
  if (from.kind == Type::Kind::Object || to.kind == Type::Kind::Object) return objects_convertible(from, to);
  if (from.kind == Type::Kind::Struct || to.kind == Type::Kind::Struct)
    return from.kind == to.kind && from.strct == to.strct;
  if (!from.is_numeric() || !to.is_numeric()) return false;
  if (is_scalarish(from)) return true;  // broadcast
  if (is_scalarish(to)) {
    *trunc = true;
    return true;
  }
  if (from.kind == Type::Kind::Matrix || to.kind == Type::Kind::Matrix) {
    if (from.kind == Type::Kind::Matrix && to.kind == Type::Kind::Matrix) {
      *trunc = from.rows > to.rows || from.cols > to.cols;
      return from.rows >= to.rows && from.cols >= to.cols;
    }
    if (from.components() == to.components()) return true;
    // fxc (shader model 1-5): a vector does not truncate into an Nx1 matrix
    // (return-implicit-conversion.shader_test, cast-componentwise-compatible.shader_test).
    if (from.kind == Type::Kind::Vector && to.kind == Type::Kind::Matrix && to.cols == 1 && to.rows > 1) return false;
    if (is_row_or_column(from) && is_row_or_column(to) && from.components() >= to.components()) {
      *trunc = true;
      return true;
    }
    return false;
  }
  *trunc = from.cols > to.cols;
  return from.cols >= to.cols;
}

bool castable(const Type& from, const Type& to) {
  bool trunc;
  // fxc (shader model 1-5): an explicit cast between a matrix and a vector, array or struct
  // truncates only from a 1xN or Nx1 matrix, or into a 1xN one; other matrices keep every
  // component (cast-componentwise-compatible.shader_test).
  bool from_matrix = from.kind == Type::Kind::Matrix && !from.array_size, to_matrix = to.kind == Type::Kind::Matrix && !to.array_size;
  if (from_matrix != to_matrix && !is_scalarish(from) && !from.is_error() && !to.is_error() &&
      from.total_components() != to.total_components()) {
    bool may_truncate = from_matrix ? (from.rows == 1 || from.cols == 1) : to.rows == 1;
    if (!may_truncate) return false;
  }
  if (convertible(from, to, &trunc)) return true;
  if (from.is_error() || to.is_error()) return true;
  // (S)0, (float4)s: a scalar becomes anything numeric.
  if (is_scalarish(from) && (to.is_numeric() || to.kind == Type::Kind::Struct)) return true;
  auto flat = [](const Type& t) {
    return t.is_numeric() || (t.array_size && t.leaf().is_numeric()) ||
           t.kind == Type::Kind::Struct;
  };
  if (flat(from) && flat(to)) return from.total_components() >= to.total_components();
  return false;
}

Type common_shape(const Type& a, const Type& b, bool* trunc, bool* ok) {
  *trunc = false;
  *ok = true;
  ScalarKind k = common_base(a.scalar, b.scalar);
  if (is_scalarish(a) && a.kind != Type::Kind::Matrix) {
    Type r = b;
    r.scalar = k;
    r.row_major = false;
    r.spelling.clear();
    return r;
  }
  if (is_scalarish(b) && b.kind != Type::Kind::Matrix) {
    Type r = a;
    r.scalar = k;
    r.row_major = false;
    r.spelling.clear();
    return r;
  }
  if (a.kind == Type::Kind::Vector && b.kind == Type::Kind::Vector) {
    *trunc = a.cols != b.cols;
    return Type::vector_of(k, std::min(a.cols, b.cols));
  }
  if (a.kind == Type::Kind::Matrix && b.kind == Type::Kind::Matrix) {
    bool le = a.rows <= b.rows && a.cols <= b.cols, ge = a.rows >= b.rows && a.cols >= b.cols;
    if (!le && !ge) {
      *ok = false;
      return Type::error();
    }
    *trunc = a.rows != b.rows || a.cols != b.cols;
    return Type::matrix_of(k, std::min(a.rows, b.rows), std::min(a.cols, b.cols));
  }
  // a vector with a matrix
  if (a.components() != b.components() && !(is_row_or_column(a) && is_row_or_column(b))) {
    *ok = false;
    return Type::error();
  }
  *trunc = a.components() != b.components();
  const Type& s = a.components() <= b.components() ? a : b;
  Type r = s.kind == Type::Kind::Vector ? Type::vector_of(k, s.cols) : Type::matrix_of(k, s.rows, s.cols);
  return r;
}

}  // namespace detail

Type arithmetic_result(const Type& a, const Type& b, bool* truncated) {
  *truncated = false;
  if (!a.is_numeric() || !b.is_numeric()) return Type::error();
  bool ok;
  Type r = detail::common_shape(a, b, truncated, &ok);
  if (!ok) return Type::error();
  return r;
}

namespace detail {

Type Checker::expr(Expr* e) {
  if (!e) return Type::error();
  e->type = expr_inner(e);
  return e->type;
}

void Checker::implicit_conversion(Expr* e, const Type& from, const Type& to, SourceLoc at, const char* what) {
  (void)e;
  bool trunc;
  if (from.is_error() || to.is_error()) return;
  if (!convertible(from, to, &trunc)) {
    diag().error("E3002", at, std::string("cannot implicitly convert ") + what + " from '" + from.str() +
                                  "' to '" + to.str() + "'");
  } else if (trunc) {
    diag().warning("W3001", at, "implicit truncation of vector type ('" + from.str() + "' to '" + to.str() + "')");
  }
}

Type Checker::expr_inner(Expr* e) {
  switch (e->kind) {
    case ExprKind::Literal: return static_cast<LiteralExpr*>(e)->lit_type;
    case ExprKind::Ident: {
      auto* id = static_cast<IdentExpr*>(e);
      id->var = lookup(id->name);
      if (!id->var) {
        if (id->name == "NULL") return Type::object_of(ObjectKind::None);
        // fxc types an unknown name in a declarator's state block as `const int`.
        if (strict_state_value_) return Type::scalar_of(ScalarKind::Int);
        if (in_state_value_ || quiet_unresolved_) return Type::error();
        diag().error("E3001", e->loc, "undeclared identifier '" + id->name + "'");
        return Type::error();
      }
      return id->var->type;
    }
    case ExprKind::Unary: {
      auto* u = static_cast<UnaryExpr*>(e);
      Type t = expr(u->operand);
      if (t.is_error()) return t;
      if (!t.is_numeric()) {
        diag().error("E3002", e->loc, "operator needs a numeric operand, not '" + t.str() + "'");
        return Type::error();
      }
      t.row_major = false;
      if (u->op == UnaryOp::Not) {
        t.scalar = ScalarKind::Bool;
      } else if (u->op == UnaryOp::BitNot) {
        if (t.scalar != ScalarKind::Int && t.scalar != ScalarKind::Uint && t.scalar != ScalarKind::Bool) {
          diag().error("E3002", e->loc, "'~' needs an integer operand, not '" + t.str() + "'");
          return Type::error();
        }
        if (t.scalar == ScalarKind::Bool) t.scalar = ScalarKind::Int;
      } else if (u->op >= UnaryOp::PreInc) {
        require_lvalue(u->operand);
      } else if (t.scalar == ScalarKind::Bool) {
        t.scalar = ScalarKind::Int;  // -b
      }
      return t;
    }
    case ExprKind::Binary: return binary(static_cast<BinaryExpr*>(e));
    case ExprKind::Assign: {
      auto* a = static_cast<AssignExpr*>(e);
      Type t = expr(a->target);
      if (a->value->kind == ExprKind::InitList) {
        diag().error("E3002", a->value->loc, "a brace list can only initialize a declaration");
        expr(a->value);
        return t;
      }
      Type v = expr(a->value);
      require_lvalue(a->target);
      if (t.is_error() || v.is_error()) return t;
      if (a->compound) {
        Type r = binary_result(a->op, t, v, a->loc);
        if (!r.is_error()) implicit_conversion(a, r, t, a->loc, "the result");
        return t;
      }
      if (t.kind == Type::Kind::Object && is_shader_object(t)) {
        diag().error("E3014", a->loc, "a shader object cannot be assigned");
        return t;
      }
      implicit_conversion(a, v, t, a->loc, "the assigned value");
      return t;
    }
    case ExprKind::Ternary: {
      auto* t = static_cast<TernaryExpr*>(e);
      Type c = expr(t->cond);
      Type a = expr(t->then_expr), b = expr(t->else_expr);
      if (c.is_error() || a.is_error() || b.is_error()) return Type::error();
      if (!c.is_numeric()) {
        diag().error("E3002", t->cond->loc, "the condition of '?:' must be numeric, not '" + c.str() + "'");
        return Type::error();
      }
      if (!a.is_numeric() || !b.is_numeric()) {
        bool trunc;
        if (convertible(b, a, &trunc) && !trunc) return a;
        diag().error("E3002", e->loc, "incompatible types in '?:': '" + a.str() + "' and '" + b.str() + "'");
        return Type::error();
      }
      bool trunc, ok;
      Type r = common_shape(a, b, &trunc, &ok);
      if (!ok) {
        diag().error("E3002", e->loc, "incompatible types in '?:': '" + a.str() + "' and '" + b.str() + "'");
        return Type::error();
      }
      if (a.scalar == ScalarKind::Bool && b.scalar == ScalarKind::Bool) r.scalar = ScalarKind::Bool;
      if (trunc) diag().warning("W3001", e->loc, "implicit truncation of vector type in '?:'");
      if (!is_scalarish(c)) {
        bool tc, okc;
        common_shape(c, r, &tc, &okc);
        if (!okc) diag().error("E3002", t->cond->loc, "the condition of '?:' does not match the shape of its values");
      }
      return r;
    }
    case ExprKind::Call: return call(static_cast<CallExpr*>(e));
    case ExprKind::Construct: return construct(static_cast<ConstructExpr*>(e));
    case ExprKind::Cast: {
      auto* c = static_cast<CastExpr*>(e);
      Type t = expr(c->operand);
      if (!t.is_error() && !castable(t, c->target))
        diag().error("E3002", e->loc, "cannot cast from '" + t.str() + "' to '" + c->target.str() + "'");
      Type r = c->target;
      r.row_major = false;
      return r;
    }
    case ExprKind::Member: return member(static_cast<MemberExpr*>(e));
    case ExprKind::Index: return index(static_cast<IndexExpr*>(e));
    case ExprKind::InitList: {
      auto* l = static_cast<InitListExpr*>(e);
      if (!in_state_value_)
        diag().error("E3002", e->loc, l->is_sampler_state ? "a sampler_state is not a value here"
                                                          : "a brace list can only initialize a declaration");
      for (Expr* it : l->items) expr(it);
      return Type::error();
    }
    case ExprKind::Compile: {
      auto* c = static_cast<CompileExpr*>(e);
      if (current_) {
        diag().error("E3013", e->loc, "shader objects cannot be created inside a function");
        return Type::error();
      }
      check_compile(c, in_state_value_);
      return Type::object_of(ObjectKind::PixelShader);
    }
  }
  return Type::error();
}

void Checker::require_lvalue(Expr* e) {
  Expr* x = e;
  while (x->kind == ExprKind::Member || x->kind == ExprKind::Index || x->kind == ExprKind::Cast) {
    if (x->kind == ExprKind::Cast) {
      // fxc (shader model 1-3) accepts a numeric cast of an l-value as an l-value when the
      // component count is kept: `(int4) f = v` stores v converted to int4 into f
      // (lhs-cast.shader_test). Arrays and structs are not.
      auto* c = static_cast<CastExpr*>(x);
      const Type& from = c->operand->type;
      if (!from.is_error() && (!from.is_numeric() || !c->target.is_numeric() || from.components() != c->target.components())) {
        diag().error("E3003", e->loc, "a cast to '" + c->target.str() + "' is not an l-value here");
        return;
      }
      x = c->operand;
      continue;
    }
    if (x->kind == ExprKind::Member) {
      auto* m = static_cast<MemberExpr*>(x);
      std::set<int> seen(m->components.begin(), m->components.end());
      if (m->field < 0 && seen.size() != m->components.size()) {
        diag().error("E3003", x->loc, "write mask '" + m->member + "' names a component twice");
        return;
      }
      x = m->base;
    } else {
      x = static_cast<IndexExpr*>(x)->base;
    }
  }
  if (x->kind != ExprKind::Ident) {
    if (!x->type.is_error()) diag().error("E3003", e->loc, "expression is not an l-value");
    return;
  }
  VarDecl* v = static_cast<IdentExpr*>(x)->var;
  if (!v) return;
  if (v->is_global && !(v->storage & kStatic)) {
    diag().error("E3003", e->loc, "cannot assign to the uniform parameter '" + v->name + "'");
  } else if (v->storage & kConst) {
    diag().error("E3003", e->loc, "cannot assign to the const variable '" + v->name + "'");
  } else if (v->is_param && (v->storage & kUniform)) {
    diag().error("E3003", e->loc, "cannot assign to the uniform parameter '" + v->name + "'");
  }
}

Type Checker::binary(BinaryExpr* b) {
  Type l = expr(b->lhs), r = expr(b->rhs);
  if (l.is_error() || r.is_error()) return Type::error();
  if (b->op == BinaryOp::Comma) return r;
  return binary_result(b->op, l, r, b->loc);
}

Type Checker::binary_result(BinaryOp op, const Type& l, const Type& r, SourceLoc loc) {
  if (!l.is_numeric() || !r.is_numeric()) {
    diag().error("E3002", loc, "no operator for '" + l.str() + "' and '" + r.str() + "'");
    return Type::error();
  }
  bool trunc, ok;
  Type t = common_shape(l, r, &trunc, &ok);
  if (!ok) {
    diag().error("E3002", loc, "operands of types '" + l.str() + "' and '" + r.str() + "' do not match");
    return Type::error();
  }
  if (trunc) diag().warning("W3001", loc, "implicit truncation of vector type ('" + l.str() + "' and '" + r.str() + "')");
  auto integral = [](ScalarKind k) {
    return k == ScalarKind::Int || k == ScalarKind::Uint || k == ScalarKind::Bool;
  };
  switch (op) {
    case BinaryOp::Less: case BinaryOp::Greater: case BinaryOp::LessEq: case BinaryOp::GreaterEq:
    case BinaryOp::Equal: case BinaryOp::NotEqual: case BinaryOp::LogicalAnd: case BinaryOp::LogicalOr:
      t.scalar = ScalarKind::Bool;
      break;
    case BinaryOp::BitAnd: case BinaryOp::BitOr: case BinaryOp::BitXor: case BinaryOp::Shl: case BinaryOp::Shr:
      if (!integral(l.scalar) || !integral(r.scalar)) {
        diag().error("E3002", loc, "bitwise operators need integer operands, not '" + l.str() + "' and '" + r.str() + "'");
        return Type::error();
      }
      if (t.scalar == ScalarKind::Bool) t.scalar = ScalarKind::Int;
      break;
    default: break;
  }
  return t;
}

Type Checker::member(MemberExpr* m) {
  Type b = expr(m->base);
  if (b.is_error()) return b;
  const std::string& s = m->member;
  if (b.kind == Type::Kind::Struct && !b.array_size) {
    // The last field of the name: a derived struct's field shadows its base's.
    for (size_t i = b.strct->fields.size(); i-- > 0;) {
      if (b.strct->fields[i].name == s) {
        m->field = int(i);
        return b.strct->fields[i].type;
      }
    }
    diag().error("E3006", m->loc, "'" + s + "' is not a member of '" + b.str() + "'");
    return Type::error();
  }
  if ((b.kind == Type::Kind::Scalar || b.kind == Type::Kind::Vector) && !b.array_size) {
    int n = b.kind == Type::Kind::Scalar ? 1 : b.cols;
    bool xyzw = false, rgba = false;
    for (char c : s) {
      int idx = -1;
      if (const char* p = c ? std::strchr("xyzw", c) : nullptr) {
        idx = int(p - "xyzw");
        xyzw = true;
      } else if (const char* q = c ? std::strchr("rgba", c) : nullptr) {
        idx = int(q - "rgba");
        rgba = true;
      }
      if (idx < 0 || idx >= n || (xyzw && rgba) || s.size() > 4) {
        m->components.clear();
        diag().error("E3006", m->loc, "invalid swizzle '" + s + "' on '" + b.str() + "'" +
                                          (xyzw && rgba ? " (xyzw and rgba cannot be mixed)" : ""));
        return Type::error();
      }
      m->components.push_back(idx);
    }
    return Type::vector_of(b.scalar, int(s.size()));
  }
  if (b.kind == Type::Kind::Matrix && !b.array_size) {
    // _m00 (zero-based) or _11 (one-based) groups, concatenated: _m00_m11, _11_22_33
    size_t i = 0;
    int based = -1;  // 0 or 1 once known; the two forms cannot be mixed
    bool bad = false;
    while (i < s.size() && !bad) {
      if (s[i] != '_') {
        bad = true;
        break;
      }
      ++i;
      bool zero = i < s.size() && s[i] == 'm';
      if (zero) ++i;
      if (based >= 0 && based != (zero ? 0 : 1)) bad = true;
      based = zero ? 0 : 1;
      if (i + 2 > s.size()) {
        bad = true;
        break;
      }
      int r = s[i] - '0', c = s[i + 1] - '0';
      if (!zero) {
        --r;
        --c;
      }
      if (r < 0 || r >= b.rows || c < 0 || c >= b.cols) bad = true;
      else m->components.push_back(r * b.cols + c);
      i += 2;
    }
    if (bad || m->components.empty() || m->components.size() > 4) {
      m->components.clear();
      diag().error("E3006", m->loc, "invalid matrix member '" + s + "' on '" + b.str() + "'");
      return Type::error();
    }
    return Type::vector_of(b.scalar, int(m->components.size()));
  }
  diag().error("E3006", m->loc, "type '" + b.str() + "' has no member '" + s + "'");
  return Type::error();
}

Type Checker::index(IndexExpr* ix) {
  Type b = expr(ix->base);
  Type i = expr(ix->index);
  if (b.is_error()) return b;
  // fxc (shader model 1-5): an int1 is not a subscript (vector-indexing.shader_test).
  if (!i.is_error() && (!i.is_numeric() || i.components() != 1 || i.vector1)) {
    diag().error("E3007", ix->index->loc, "a subscript must be a scalar, not '" + i.str() + "'");
    return Type::error();
  }
  int limit = 0;
  Type r;
  if (b.array_size) {
    limit = b.array_size;
    r = b.element();
  } else if (b.kind == Type::Kind::Scalar && strict_state_value_) {
    diag().error("E3007", ix->loc, "type '" + b.str() + "' cannot be subscripted");
    return Type::error();
  } else if (b.kind == Type::Kind::Vector || b.kind == Type::Kind::Scalar) {
    limit = b.cols;
    r = Type::scalar_of(b.scalar);
  } else if (b.kind == Type::Kind::Matrix) {
    limit = b.rows;
    r = Type::vector_of(b.scalar, b.cols);
  } else {
    diag().error("E3007", ix->loc, "type '" + b.str() + "' cannot be subscripted");
    return Type::error();
  }
  long long k;
  // fxc does not check the bounds in a state value (state-block-syntax.shader_test).
  if (!strict_state_value_ && fold_int(ix->index, &k) && (k < 0 || k >= limit)) {
    diag().error("E3007", ix->index->loc, "index " + std::to_string(k) + " is out of bounds for '" + b.str() + "'");
    return Type::error();
  }
  return r;
}

Type Checker::construct(ConstructExpr* c) {
  int n = 0;
  bool ok = true;
  for (Expr* a : c->args) {
    Type t = expr(a);
    if (t.is_error()) {
      ok = false;
    } else if (!t.is_numeric() && !(t.array_size && t.leaf().is_numeric()) &&
               t.kind != Type::Kind::Struct) {
      diag().error("E3009", a->loc, "a constructor argument must be numeric, not '" + t.str() + "'");
      ok = false;
    } else {
      n += t.total_components();
    }
  }
  Type r = c->target;
  r.row_major = false;
  if (!c->target.is_numeric()) {
    diag().error("E3009", c->loc, "'" + c->target.str() + "' cannot be constructed");
    return Type::error();
  }
  int need = c->target.components();
  if (ok && !(n == need || (c->args.size() == 1 && n == 1)))
    diag().error("E3009", c->loc, "wrong number of components for a constructor of '" + c->target.str() +
                                      "': " + std::to_string(n) + " given, " + std::to_string(need) + " needed");
  return r;
}

namespace {
// A local's brace list may hold objects where its type has them, scalars where it has
// scalars (fxc: struct {int2; Texture2D; float;} a = {1, 2, tex, 4},
// cast-componentwise-equal.shader_test). The leaves are typed.
bool objects_in_place(const std::vector<Expr*>& leaves, const Type& target) {
  std::vector<FlatSlot> want;
  if (!flat_slots(target, &want)) return false;
  size_t p = 0;
  for (const Expr* leaf : leaves) {
    std::vector<FlatSlot> got;
    if (leaf->kind == ExprKind::InitList || leaf->kind == ExprKind::Compile ||
        !flat_slots(leaf->type, &got))
      return false;
    for (const FlatSlot& g : got) {
      if (p >= want.size() || !slots_match(g, want[p], false)) return false;
      ++p;
    }
  }
  return p == want.size();
}
}  // namespace

// The scalars and objects of a brace list, nested lists flattened.
void Checker::flatten_init(Expr* e, std::vector<Expr*>* leaves) {
  if (e->kind == ExprKind::InitList && !static_cast<InitListExpr*>(e)->is_sampler_state) {
    for (Expr* it : static_cast<InitListExpr*>(e)->items) flatten_init(it, leaves);
    return;
  }
  leaves->push_back(e);
}

bool Checker::check_initializer(Expr* init, Type* target, bool implicit_size, bool global, SourceLoc at) {
  auto* list = init->kind == ExprKind::InitList ? static_cast<InitListExpr*>(init) : nullptr;
  if (list && list->is_sampler_state) {
    Type el = target->element();
    if (!is_sampler(el) || target->leaf_count() > 1) {
      diag().error("E3002", init->loc, "cannot initialize '" + target->str() + "' with a sampler_state");
      return true;
    }
    check_state_block(list->sampler_states);
    return true;
  }
  if (!list) {
    Type t;
    if (init->kind == ExprKind::Compile) {
      if (!global) {
        diag().error("E3013", init->loc, "shader objects cannot be created inside a function");
        return true;
      }
      check_compile(static_cast<CompileExpr*>(init), false);
      if (!is_shader_object(*target))
        diag().error("E3002", init->loc, "cannot initialize '" + target->str() + "' with a compiled shader");
      return true;
    }
    t = expr(init);
    if (is_shader_object(*target) && !(t.kind == Type::Kind::Object && t.object == ObjectKind::None) &&
        !(init->kind == ExprKind::Call && static_cast<CallExpr*>(init)->name == "ConstructGSWithSO")) {
      if (!t.is_error())
        diag().error("E3014", init->loc, "a shader variable is initialized with compile, CompileShader or NULL");
      return true;
    }
    if (implicit_size) {
      // `float4 b[] = a;` takes its size from the array (or struct) it copies, when the
      // components fill whole elements (initializer-implicit-array.shader_test).
      int per = target->components();  // one element's scalars
      bool aggregate = t.array_size || t.kind == Type::Kind::Struct;
      if (!aggregate || per <= 0 || t.total_components() % per != 0 || t.total_components() == 0) {
        diag().error("E2006", at, "an array without a size needs a brace-list initializer or an array of whole elements");
        return true;
      }
      target->array_size = t.total_components() / per;
    }
    implicit_conversion(init, t, *target, init->loc, "the initializer");
    return true;
  }
  std::vector<Expr*> leaves;
  flatten_init(init, &leaves);
  Type el = target->element();
  // Arrays of objects (samplers with sampler_state): one item per element.
  if (el.kind == Type::Kind::Object) {
    for (Expr* leaf : leaves) {
      if (leaf->kind == ExprKind::InitList) {  // sampler_state
        Type one = target->leaf();
        check_initializer(leaf, &one, false, global, leaf->loc);
      } else if (leaf->kind == ExprKind::Compile) {
        check_compile(static_cast<CompileExpr*>(leaf), false);
      } else {
        Type t = expr(leaf);
        implicit_conversion(leaf, t, target->leaf(), leaf->loc, "the initializer");
      }
    }
    int count = int(leaves.size());
    int per = target->element().leaf_count();  // objects in one element
    if (implicit_size) target->array_size = count >= per && count % per == 0 ? count / per : 1;
    if (count != target->leaf_count())
      diag().error("E3018", init->loc,
                   "the initializer has " + std::to_string(count) + " element(s); '" +
                       target->str() + "' needs " + std::to_string(target->leaf_count()));
    return true;
  }
  int n = 0;
  bool holds_object = false, ok = true;
  for (Expr* leaf : leaves) {
    if (leaf->kind == ExprKind::InitList || leaf->kind == ExprKind::Compile) {
      holds_object = true;  // sampler_state or a compiled shader among numbers
      if (leaf->kind == ExprKind::Compile && global) check_compile(static_cast<CompileExpr*>(leaf), false);
      continue;
    }
    Type t = expr(leaf);
    if (t.is_error()) {
      ok = false;
      continue;
    }
    if (t.kind == Type::Kind::Object) {
      if (t.object == ObjectKind::String && el.kind == Type::Kind::Object && el.object == ObjectKind::String) {
        ++n;
        continue;
      }
      holds_object = true;
      continue;
    }
    if (!t.is_numeric() && !(t.array_size && t.leaf().is_numeric()) &&
        t.kind != Type::Kind::Struct) {
      diag().error("E3002", leaf->loc, "'" + t.str() + "' cannot be part of a numeric initializer");
      ok = false;
      continue;
    }
    n += t.total_components();
  }
  if (holds_object) {
    if (!global) {
      if (ok && !objects_in_place(leaves, *target))
        diag().error("E3002", init->loc,
                     "an initializer of '" + target->str() + "' holds objects where '" +
                         target->str() + "' has none");
      return true;
    }
    // fxc keeps the variable and drops a default value whose types do not match.
    diag().warning("W3002", init->loc, "the initializer of '" + target->str() +
                                           "' holds an object value; the default value is discarded");
    return false;
  }
  if (!ok) return true;
  int per = el.total_components();
  if (implicit_size) {
    if (per <= 0 || n % per != 0 || n == 0) {
      diag().error("E3018", init->loc, "the initializer has " + std::to_string(n) +
                                           " component(s), not a whole number of '" + el.str() + "'");
      return true;
    }
    target->array_size = n / per;
    return true;
  }
  int need = target->total_components();
  if (n != need)
    diag().error("E3018", init->loc, "the initializer has " + std::to_string(n) + " component(s); '" +
                                         target->str() + "' needs " + std::to_string(need));
  return true;
}

}  // namespace detail
}  // namespace fxr::fx
