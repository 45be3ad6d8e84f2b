// Profile limits of a compiled entry point (d3d9-reference.md §5.5–§5.7), checked over the
// entry and every function it calls: derivatives (pixel shaders, not ps_2_0), texture-lookup
// forms (lod: shader model 3; gradients: ps_2_a/ps_3_0; vertex shaders: lod only, vs_3_0),
// clip/discard (pixel shaders), VPOS/VFACE (ps_3_0), interpolator and output semantics,
// bitwise operators and texture methods (shader model 4). Errors are E5010.
#include <functional>
#include <set>

#include "fx/intrinsics.h"
#include "fx/lower.h"
#include "fx/sema_impl.h"

namespace fxr::fx {

namespace {

class LimitChecker {
 public:
  LimitChecker(const ShaderProfile& p, const std::string& name, Diagnostics& d) : p_(p), name_(name), diags_(d) {}

  void function(const FunctionDecl* f) {
    if (!f || !f->body || !seen_.insert(f).second) return;
    stmt(f->body);
  }

  void signature(const FunctionDecl* entry) {
    for (const VarDecl* p : entry->params) {
      if (p->storage & kUniform) continue;
      bool out = (p->storage & kOut) != 0, in = !out || (p->storage & kIn);
      if (in) semantics(p->type, p->semantic, p->loc, /*output=*/false);
      if (out) semantics(p->type, p->semantic, p->loc, /*output=*/true);
    }
    if (!entry->return_type.is_void()) semantics(entry->return_type, entry->return_semantic, entry->loc, true);
  }

  bool ok() const { return !failed_; }

 private:
  const ShaderProfile& p_;
  std::string name_;
  Diagnostics& diags_;
  std::set<const FunctionDecl*> seen_;
  bool failed_ = false;

  bool pixel() const { return p_.stage == ShaderStage::Pixel; }
  void limit(SourceLoc loc, const std::string& what) {
    failed_ = true;
    diags_.error("E5010", loc, what + " (profile " + name_ + ")");
  }

  void semantics(const Type& t, const std::string& sem, SourceLoc loc, bool output) {
    if (t.kind == Type::Kind::Struct && t.strct) {
      for (const FieldDecl& f : t.strct->fields) semantics(f.type, f.semantic, f.loc, output);
      return;
    }
    if (sem.empty()) return;
    std::string c = canonical_semantic(sem);
    size_t digits = c.find_first_of("0123456789");
    std::string base = c.substr(0, digits);
    int index = digits == std::string::npos ? 0 : std::atoi(c.c_str() + digits);
    int count = t.leaf_count();
    int last = index + count - 1;
    bool sm3 = p_.major >= 3;
    if (pixel() && !output && (base == "VPOS" || base == "VFACE") && !sm3)
      limit(loc, "the input semantic " + sem + " needs ps_3_0");
    bool varying = (pixel() && !output) || (!pixel() && output);
    if (varying && base == "TEXCOORD" && last > (sm3 ? 9 : 7))
      limit(loc, "semantic " + sem + " is beyond the " + std::to_string(sm3 ? 10 : 8) + " texture coordinates of the profile");
    if (varying && base == "COLOR" && last > (sm3 ? 9 : 1))
      limit(loc, "semantic " + sem + " is beyond the colour registers of the profile");
    if (pixel() && output && base == "COLOR" && last > 3) limit(loc, "a pixel shader writes at most COLOR0 to COLOR3, not " + sem);
    if (!pixel() && !output && last > 15 && base != "POSITIONT") limit(loc, "vertex input " + sem + " is beyond the 16 input registers");
  }

  void stmt(const Stmt* s) {
    if (!s) return;
    switch (s->kind) {
      case StmtKind::Block:
        for (const Stmt* c : static_cast<const BlockStmt*>(s)->stmts) stmt(c);
        break;
      case StmtKind::Decl:
        for (const VarDecl* v : static_cast<const DeclStmt*>(s)->vars) expr(v->init);
        break;
      case StmtKind::ExprStmt: expr(static_cast<const ExprStmt*>(s)->expr); break;
      case StmtKind::If: {
        auto* i = static_cast<const IfStmt*>(s);
        expr(i->cond);
        stmt(i->then_stmt);
        stmt(i->else_stmt);
        break;
      }
      case StmtKind::For: {
        auto* f = static_cast<const ForStmt*>(s);
        stmt(f->init);
        expr(f->cond);
        expr(f->step);
        stmt(f->body);
        break;
      }
      case StmtKind::While:
      case StmtKind::DoWhile: {
        auto* w = static_cast<const WhileStmt*>(s);
        expr(w->cond);
        stmt(w->body);
        break;
      }
      case StmtKind::Return: expr(static_cast<const ReturnStmt*>(s)->value); break;
      case StmtKind::Discard:
        if (!pixel()) limit(s->loc, "'discard' is only available in a pixel shader");
        break;
      case StmtKind::Switch: {
        auto* sw = static_cast<const SwitchStmt*>(s);
        expr(sw->value);
        for (const SwitchCase& c : sw->cases)
          for (const Stmt* x : c.stmts) stmt(x);
        break;
      }
      default: break;
    }
  }

  void expr(const Expr* e) {
    if (!e) return;
    switch (e->kind) {
      case ExprKind::Unary: {
        auto* u = static_cast<const UnaryExpr*>(e);
        if (u->op == UnaryOp::BitNot) limit(e->loc, "bitwise operators need shader model 4");
        expr(u->operand);
        break;
      }
      case ExprKind::Binary: {
        auto* b = static_cast<const BinaryExpr*>(e);
        switch (b->op) {
          case BinaryOp::BitAnd: case BinaryOp::BitOr: case BinaryOp::BitXor: case BinaryOp::Shl:
          case BinaryOp::Shr:
            limit(e->loc, "bitwise operators need shader model 4");
            break;
          default: break;
        }
        expr(b->lhs);
        expr(b->rhs);
        break;
      }
      case ExprKind::Assign: {
        auto* a = static_cast<const AssignExpr*>(e);
        if (a->compound && (a->op == BinaryOp::BitAnd || a->op == BinaryOp::BitOr || a->op == BinaryOp::BitXor ||
                            a->op == BinaryOp::Shl || a->op == BinaryOp::Shr))
          limit(e->loc, "bitwise operators need shader model 4");
        expr(a->target);
        expr(a->value);
        break;
      }
      case ExprKind::Ternary: {
        auto* t = static_cast<const TernaryExpr*>(e);
        expr(t->cond);
        expr(t->then_expr);
        expr(t->else_expr);
        break;
      }
      case ExprKind::Call: call(static_cast<const CallExpr*>(e)); break;
      case ExprKind::Construct:
        for (const Expr* a : static_cast<const ConstructExpr*>(e)->args) expr(a);
        break;
      case ExprKind::Cast: expr(static_cast<const CastExpr*>(e)->operand); break;
      case ExprKind::Member: expr(static_cast<const MemberExpr*>(e)->base); break;
      case ExprKind::Index: {
        auto* ix = static_cast<const IndexExpr*>(e);
        expr(ix->base);
        expr(ix->index);
        break;
      }
      case ExprKind::InitList:
        for (const Expr* it : static_cast<const InitListExpr*>(e)->items) expr(it);
        break;
      default: break;
    }
  }

  void call(const CallExpr* c) {
    for (const Expr* a : c->args) expr(a);
    if (c->is_method) {
      // fxc compiles Sample / SampleLevel / SampleBias / SampleGrad at shader model 2/3 as
      // combined samplers (vkd3d corpus, native: sampler.shader_test, combined-samplers).
      const std::string& m = c->name;
      // Load too, as a texel fetch (combined-samplers.shader_test compiles it natively at
      // shader model 2/3; vertex shaders fetch textures only from vs_3_0).
      bool sm1_method = m == "Sample" || m == "SampleLevel" || m == "SampleBias" || m == "SampleGrad";
      if (m == "Load") {
        if (!pixel() && p_.major < 3)
          limit(c->loc, "a vertex shader reads textures only from vs_3_0");
        return;
      }
      if (!sm1_method) limit(c->loc, "texture methods such as '" + m + "' need shader model 4");
      else if (!pixel() && m != "SampleLevel") limit(c->loc, "a vertex shader samples textures only with SampleLevel");
      else if (m == "SampleLevel" && p_.major < 3) limit(c->loc, "'SampleLevel' needs shader model 3");
      else if (m == "SampleGrad" && p_.major < 3 && !p_.minor) limit(c->loc, "'SampleGrad' needs ps_2_a or ps_3_0");
      return;
    }
    if (c->callee) {
      function(c->callee);
      return;
    }
    if (c->intrinsic < 0) return;
    Intrinsic id = Intrinsic(c->intrinsic);
    std::string n = intrinsic_info(id).name;
    bool sm3 = p_.major >= 3, ps2x = pixel() && (p_.major > 2 || p_.minor > 0);
    if (id == Intrinsic::ddx || id == Intrinsic::ddy || id == Intrinsic::fwidth) {
      if (!pixel()) limit(c->loc, "'" + n + "' is only available in a pixel shader");
      else if (!ps2x) limit(c->loc, "'" + n + "' needs ps_2_a or ps_3_0");
      return;
    }
    if (id == Intrinsic::clip) {
      if (!pixel()) limit(c->loc, "'clip' is only available in a pixel shader");
      return;
    }
    if (n.rfind("tex", 0) != 0) return;
    bool lod = n.size() > 3 && n.compare(n.size() - 3, 3, "lod") == 0;
    bool grad = (n.size() > 4 && n.compare(n.size() - 4, 4, "grad") == 0) || c->args.size() == 4;
    if (!pixel()) {
      if (!lod) limit(c->loc, "a vertex shader samples textures only with tex*lod, not '" + n + "'");
      else if (!sm3) limit(c->loc, "'" + n + "' in a vertex shader needs vs_3_0");
      return;
    }
    if (lod && !sm3) limit(c->loc, "'" + n + "' needs shader model 3");
    if (grad && !ps2x) limit(c->loc, "gradient texture lookups ('" + n + "' with derivatives) need ps_2_a or ps_3_0");
  }
};

}  // namespace

bool check_profile_limits(const Ast& ast, const FunctionDecl* entry, const ShaderProfile& profile,
                          Diagnostics& diags) {
  (void)ast;
  if (!entry) return true;
  std::string name = std::string(profile.stage == ShaderStage::Pixel ? "ps_" : "vs_") +
                     std::to_string(profile.major) + "_" + (profile.minor ? "x" : "0");
  LimitChecker lc(profile, name, diags);
  lc.signature(entry);
  lc.function(entry);
  return lc.ok();
}

}  // namespace fxr::fx
