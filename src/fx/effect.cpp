// Building the effect model from a checked syntax tree.
//
// Diagnostic codes (stable): E4001 unknown state, E4002 bad state value, E4003 bad state
// index, E4004 duplicate technique or pass name, E4005 shader target is not a function,
// E4006 bad shader profile, E4007 no techniques, E4009 construct not valid in fx_2_0
// (technique11, fxgroup); W4001 parameter default not constant, W4003 D3D10 state entry
// ignored; E9003 shader model 4+ profile (not implemented).
//
// Targets: an fx_2_0 effect interprets the states of its `technique` blocks strictly;
// technique10 blocks are read and reported, their states interpreted where they mean
// something in Direct3D 9 and otherwise ignored (fx_2_0 does not keep them). A shader
// target (EffectTarget::Shader) interprets every state quietly.
#include "fx/effect.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstring>
#include <set>

#include "fx/parser.h"
#include "fx/sema.h"

namespace fxr::fx {

namespace {
bool iequals(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}
uint32_t float_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
}  // namespace

const AnnotationValue* Parameter::annotation(const std::string& n) const {
  for (const AnnotationValue& a : annotations)
    if (iequals(a.name, n)) return &a;
  return nullptr;
}

std::unique_ptr<Effect> Effect::load(const std::string& path, const EffectOptions& opts,
                                     Diagnostics& diags, std::shared_ptr<SourceManager>* sm_out) {
  auto sm = std::make_shared<SourceManager>();
  if (sm_out) *sm_out = sm;
  std::optional<uint32_t> file = sm->load(path);
  if (!file) {
    diags.error("E6001", SourceLoc{}, "cannot read effect file '" + path + "'");
    return nullptr;
  }
  return from_tokens(sm, *file, opts, diags);
}

std::unique_ptr<Effect> Effect::load_text(const std::string& name, const std::string& text,
                                          const EffectOptions& opts, Diagnostics& diags,
                                          std::shared_ptr<SourceManager>* sm_out) {
  auto sm = std::make_shared<SourceManager>();
  if (sm_out) *sm_out = sm;
  uint32_t file = sm->add(name, text);
  return from_tokens(sm, file, opts, diags);
}

std::unique_ptr<Effect> Effect::from_tokens(std::shared_ptr<SourceManager> sm, uint32_t file,
                                            const EffectOptions& opts, Diagnostics& diags) {
  std::vector<PragmaDirective> pragmas;
  TokenList toks = preprocess(*sm, file, opts.preprocess, diags, &pragmas);
  if (diags.has_errors()) return nullptr;
  auto fx = std::unique_ptr<Effect>(new Effect());
  static std::atomic<uint64_t> next_serial{1};
  fx->serial_ = next_serial.fetch_add(1);
  fx->sm_ = sm;
  fx->target_ = opts.target;
  fx->main_file_ = file;
  fx->ast_ = std::make_unique<Ast>();
  parse(toks, pragmas, *fx->ast_, diags);
  if (diags.has_errors()) return nullptr;
  CheckOptions co;
  co.effect = opts.target == EffectTarget::Effect;
  check(*fx->ast_, diags, co);
  if (diags.has_errors()) return nullptr;
  if (!fx->build(diags) || diags.has_errors()) return nullptr;
  return fx;
}

std::vector<AnnotationValue> Effect::annotations(const std::vector<Annotation>& in, Diagnostics& diags) {
  std::vector<AnnotationValue> out;
  for (const Annotation& a : in) {
    AnnotationValue v;
    v.name = a.name;
    v.type = a.type;
    v.loc = a.loc;
    if (a.value && a.value->kind == ExprKind::Literal &&
        static_cast<const LiteralExpr*>(a.value)->lit_type.kind == Type::Kind::Object) {
      v.text = static_cast<const LiteralExpr*>(a.value)->text;
    } else if (a.value &&
               (a.type.is_numeric() || (a.type.array_size && a.type.leaf().is_numeric()))) {
      Diagnostics quiet;
      if (!eval_constant(*ast_, a.value, a.type, &v.numbers, nullptr, quiet))
        diags.warning("W4001", a.loc, "annotation '" + a.name + "' is not a constant; ignored");
    }
    out.push_back(std::move(v));
  }
  return out;
}

const Parameter* Effect::parameter_of(const VarDecl* d) const {
  auto it = decl_index_.find(d);
  return it == decl_index_.end() ? nullptr : &params_[it->second];
}

Parameter* Effect::find_parameter(const std::string& name) {
  auto it = param_index_.find(name);
  return it == param_index_.end() ? nullptr : &params_[it->second];
}
const Parameter* Effect::find_parameter(const std::string& name) const {
  auto it = param_index_.find(name);
  return it == param_index_.end() ? nullptr : &params_[it->second];
}

const TechniqueModel* Effect::find_technique(const std::string& name) const {
  if (techniques_.empty()) return nullptr;
  if (name.empty()) return &techniques_.front();
  for (const TechniqueModel& t : techniques_)
    if (t.name == name) return &t;
  return nullptr;
}

bool Effect::build(Diagnostics& diags) {
  // Parameters, in declaration order; defaults evaluated as constants (they may refer to
  // earlier parameters' values).
  params_.reserve(ast_->globals.size());
  for (const VarDecl* g : ast_->globals) {
    Parameter p;
    p.decl = g;
    p.name = g->name;
    p.semantic = g->semantic;
    p.type = g->type;
    p.is_static = (g->storage & kStatic) != 0;
    p.annotations = annotations(g->annotations, diags);
    if (g->init) {
      if (g->init->kind == ExprKind::Literal &&
          static_cast<const LiteralExpr*>(g->init)->lit_type.kind == Type::Kind::Object) {
        p.string_value = static_cast<const LiteralExpr*>(g->init)->text;
        p.has_default = true;
      } else if (g->type.is_numeric() || (g->type.array_size && g->type.leaf().is_numeric()) ||
                 g->type.kind == Type::Kind::Struct) {
        Diagnostics quiet;
        auto lookup = [this](const VarDecl* v, std::vector<float>* out) {
          const Parameter* q = parameter_of(v);
          if (!q || q->value.empty()) return false;
          *out = q->value;
          return true;
        };
        if (eval_constant(*ast_, g->init, g->type, &p.value, lookup, quiet)) p.has_default = true;
        else p.value.clear();
      }
    }
    if (p.value.empty() && g->type.total_components() > 0 && g->type.kind != Type::Kind::Object)
      p.value.assign(size_t(g->type.total_components()), 0.0f);
    param_index_.emplace(p.name, params_.size());
    decl_index_.emplace(g, params_.size());
    params_.push_back(std::move(p));
  }
  // Sampler states of sampler parameters are checked against the table (D3D10 state
  // objects such as `BlendState b { ... }` are not D3D9 sampler states: not interpreted).
  for (size_t i = 0; i < ast_->globals.size(); ++i) {
    const VarDecl* g = ast_->globals[i];
    bool sampler = g->type.kind == Type::Kind::Object && g->type.object >= ObjectKind::Sampler &&
                   g->type.object <= ObjectKind::SamplerCube && g->type.spelling.empty();
    Diagnostics quiet;
    Diagnostics& d = sampler && target_ == EffectTarget::Effect ? diags : quiet;
    for (const StateAssignment* sa : g->sampler_states) {
      StateValue sv;
      if (state_value(*sa, true, &sv, d)) params_[i].sampler_states.push_back(sv);
    }
  }
  if (target_ == EffectTarget::Effect) {
    if (ast_->techniques.empty())
      diags.error("E4007", SourceLoc{main_file_, 0, 0}, "the effect has no technique");
    for (const FxGroupDecl* g : ast_->groups)
      diags.error("E4009", g->loc, "fxgroup '" + g->name + "' is fx_5_0 syntax, not valid in an fx_2_0 effect");
    for (const TechniqueDecl* t : ast_->techniques)
      if (t->keyword == "technique11" && t->group.empty())
        diags.error("E4009", t->loc, "technique11 is not valid in an fx_2_0 effect");
  }
  std::set<std::string> tech_names;
  for (const TechniqueDecl* t : ast_->techniques) {
    TechniqueModel tm;
    tm.name = t->name;
    tm.loc = t->loc;
    tm.is_technique10 = t->is_technique10;
    tm.annotations = annotations(t->annotations, diags);
    if (!t->name.empty() && !tech_names.insert(t->name).second)
      diags.error("E4004", t->loc, "technique '" + t->name + "' is defined twice");
    std::set<std::string> pass_names;
    for (const PassDecl* p : t->passes) {
      PassModel pm;
      pm.name = p->name;
      pm.loc = p->loc;
      pm.annotations = annotations(p->annotations, diags);
      if (!p->name.empty() && !pass_names.insert(p->name).second)
        diags.error("E4004", p->loc, "pass '" + p->name + "' is defined twice in technique '" + t->name + "'");
      build_pass(*p, *t, &pm, diags);
      tm.passes.push_back(std::move(pm));
    }
    techniques_.push_back(std::move(tm));
  }
  return !diags.has_errors();
}

void Effect::build_pass(const PassDecl& p, const TechniqueDecl& t, PassModel* pm, Diagnostics& diags) {
  Diagnostics quiet;
  bool strict = target_ == EffectTarget::Effect && !t.is_technique10;
  Diagnostics& d = strict ? diags : quiet;
  for (const StateAssignment* sa : p.states) {
    StateValue sv;
    if (!state_value(*sa, false, &sv, d)) continue;
    if (!sv.info) continue;  // an ignored D3D10 entry
    // The last of repeated assignments to one state wins.
    for (auto it = pm->states.begin(); it != pm->states.end(); ++it)
      if (it->info == sv.info && it->index == sv.index) {
        pm->states.erase(it);
        break;
      }
    if (sv.info->kind == StateValueKind::VertexShader) pm->vertex_shader = sv.compile;
    if (sv.info->kind == StateValueKind::PixelShader) pm->pixel_shader = sv.compile;
    pm->states.push_back(sv);
  }
}

// VertexShader / PixelShader: `compile PROFILE fn(args)`, a shader variable, NULL.
bool Effect::shader_state(const StateInfo* info, const Expr* v, StateValue* out, Diagnostics& diags) {
  bool vertex = info->kind == StateValueKind::VertexShader;
  if (v->kind == ExprKind::Compile) {
    auto* c = static_cast<const CompileExpr*>(v);
    std::string l;
    for (char ch : c->profile) l += char(std::tolower(static_cast<unsigned char>(ch)));
    if (l.rfind(vertex ? "vs_" : "ps_", 0) != 0) {
      diags.error("E4006", c->profile_loc.line ? c->profile_loc : c->loc,
                  "profile '" + c->profile + "' cannot be the " + info->name);
      return false;
    }
    if (!c->call || !c->call->callee) return false;  // reported by the checker
    out->compile = c;
    return true;
  }
  if (v->kind == ExprKind::Ident) {
    const std::string& n = static_cast<const IdentExpr*>(v)->name;
    if (iequals(n, "NULL")) return true;
    const Parameter* p = find_parameter(n);
    if (p && p->decl->type.kind == Type::Kind::Object &&
        (p->decl->type.object == ObjectKind::VertexShader || p->decl->type.object == ObjectKind::PixelShader)) {
      if ((p->decl->type.object == ObjectKind::VertexShader) != vertex) {
        diags.error("E4002", v->loc, "'" + n + "' is not a " + std::string(vertex ? "vertex" : "pixel") + " shader");
        return false;
      }
      out->reference = p;
      if (p->decl->init && p->decl->init->kind == ExprKind::Compile)
        return shader_state(info, p->decl->init, out, diags);
      return true;
    }
  }
  if (v->kind == ExprKind::Index && static_cast<const IndexExpr*>(v)->base->kind == ExprKind::Ident) {
    // vs_array[i]: an element of an array of shaders; a constant index picks its compile
    // target, a parameter index is chosen by the host when the pass is applied.
    auto* ix = static_cast<const IndexExpr*>(v);
    const Parameter* p = find_parameter(static_cast<const IdentExpr*>(ix->base)->name);
    if (p && p->decl->type.array_size && p->decl->type.kind == Type::Kind::Object &&
        (p->decl->type.object == ObjectKind::VertexShader) == vertex &&
        (p->decl->type.object == ObjectKind::VertexShader || p->decl->type.object == ObjectKind::PixelShader)) {
      out->reference = p;
      const Expr* i = ix->index;
      if (i->kind == ExprKind::Literal && p->decl->init && p->decl->init->kind == ExprKind::InitList) {
        const auto& items = static_cast<const InitListExpr*>(p->decl->init)->items;
        size_t k = size_t(static_cast<const LiteralExpr*>(i)->value);
        if (k < items.size() && items[k]->kind == ExprKind::Compile) return shader_state(info, items[k], out, diags);
      }
      return true;
    }
  }
  if (v->kind == ExprKind::Literal && static_cast<const LiteralExpr*>(v)->value == 0) return true;
  diags.error("E4002", v->loc, "bad value for state '" + std::string(info->name) +
                                   "': expected 'compile PROFILE function()', a shader variable or NULL");
  return false;
}

// Interprets one `Name[i] = value;` (or a D3D10 `SetVertexShader(...)` entry) with the
// state table.
bool Effect::state_value(const StateAssignment& sa, bool in_sampler, StateValue* out, Diagnostics& diags) {
  if (sa.is_asm) return false;  // E9001, reported by the parser
  if (sa.is_call) {
    out->loc = sa.loc;
    const char* state = sa.name == "SetVertexShader" ? "VertexShader" : sa.name == "SetPixelShader" ? "PixelShader" : nullptr;
    if (!state || sa.call_args.size() != 1) {
      diags.warning("W4003", sa.loc, "'" + sa.name + "(...)' is a Direct3D 10 state entry; ignored");
      out->info = nullptr;
      return true;
    }
    out->info = find_state(state, false);
    return shader_state(out->info, sa.call_args[0], out, diags);
  }
  const StateInfo* info = find_state(sa.name, in_sampler);
  if (!info) {
    diags.error("E4001", sa.loc, "unknown " + std::string(in_sampler ? "sampler" : "render") + " state '" + sa.name + "'");
    return false;
  }
  out->info = info;
  out->loc = sa.loc;
  out->index = sa.index < 0 ? 0 : sa.index;
  if (sa.index >= 0 && (info->index_count == 0 || sa.index >= info->index_count)) {
    // A non-indexed state written with [0] is accepted (FX Composer writes Texture[0]).
    if (!(info->index_count == 0 && sa.index == 0)) {
      diags.error("E4003", sa.loc, "state '" + sa.name + "' index " + std::to_string(sa.index) + " is out of range");
      return false;
    }
  }
  const Expr* v = sa.value;
  if (!v) return false;
  auto bad = [&](const std::string& why) {
    diags.error("E4002", v->loc, "bad value for state '" + std::string(info->name) + "': " + why);
    return false;
  };
  // Strip parentheses-free forms: (param) parses as the identifier itself.
  switch (info->kind) {
    case StateValueKind::VertexShader:
    case StateValueKind::PixelShader: return shader_state(info, v, out, diags);
    case StateValueKind::Texture:
    case StateValueKind::Sampler: {
      if (v->kind == ExprKind::Ident) {
        const std::string& n = static_cast<const IdentExpr*>(v)->name;
        if (iequals(n, "NULL")) return true;
        if (const Parameter* p = find_parameter(n)) {
          out->reference = p;
          return true;
        }
        return bad("unknown parameter '" + n + "'");
      }
      if (v->kind == ExprKind::Index) return true;  // <Array[i]>: resolved by the host
      if (v->kind == ExprKind::Literal) return true;
      return bad("expected a parameter reference");
    }
    default: break;
  }
  // Named values (enum names, TRUE/FALSE), possibly OR-ed: written as identifiers and '|'.
  std::string text;
  std::function<bool(const Expr*)> spell = [&](const Expr* e) -> bool {
    if (e->kind == ExprKind::Ident) {
      text += static_cast<const IdentExpr*>(e)->name;
      return true;
    }
    if (e->kind == ExprKind::Binary && static_cast<const BinaryExpr*>(e)->op == BinaryOp::BitOr) {
      auto* b = static_cast<const BinaryExpr*>(e);
      if (!spell(b->lhs)) return false;
      text += "|";
      return spell(b->rhs);
    }
    if (e->kind == ExprKind::Literal && static_cast<const LiteralExpr*>(e)->lit_type.scalar != ScalarKind::Float) {
      text += std::to_string(uint64_t(static_cast<const LiteralExpr*>(e)->value));
      return true;
    }
    return false;
  };
  if (info->kind != StateValueKind::Float && info->kind != StateValueKind::Matrix &&
      info->kind != StateValueKind::Vector4 && info->kind != StateValueKind::Vector3 && spell(v)) {
    if (auto val = parse_state_value_expr(*info, text)) {
      out->value = *val;
      return true;
    }
    if (v->kind == ExprKind::Literal && static_cast<const LiteralExpr*>(v)->lit_type.scalar == ScalarKind::Bool) {
      out->value = static_cast<const LiteralExpr*>(v)->value != 0;
      return true;
    }
  }
  // A parameter's value, or a constant expression.
  const Parameter* ref = nullptr;
  if (v->kind == ExprKind::Ident) ref = find_parameter(static_cast<const IdentExpr*>(v)->name);
  std::vector<float> nums;
  if (ref) {
    out->reference = ref;
    nums = ref->value;
  } else {
    Diagnostics quiet;
    Type want = Type::scalar_of(ScalarKind::Float);
    if (info->kind == StateValueKind::Matrix) want = Type::matrix_of(ScalarKind::Float, 4, 4);
    if (info->kind == StateValueKind::Vector4) want = Type::vector_of(ScalarKind::Float, 4);
    if (info->kind == StateValueKind::Vector3) want = Type::vector_of(ScalarKind::Float, 3);
    // Identifiers in the expression are parameters; the checker has not resolved them.
    auto lookup = [this](const VarDecl* d, std::vector<float>* o) {
      const Parameter* q = parameter_of(d);
      if (!q) return false;
      *o = q->value;
      return true;
    };
    if ((v->type.is_error() || v->type.is_void()) && v->kind != ExprKind::InitList)
      return bad(text.empty() ? "not a constant" : "'" + text + "' is not a value of this state");
    if (!eval_constant(*ast_, v, want, &nums, lookup, quiet) || nums.empty())
      return bad(text.empty() ? "not a constant" : "'" + text + "' is not a value of this state");
  }
  if (nums.empty()) return bad("no value");
  out->numbers = nums;
  switch (info->kind) {
    case StateValueKind::Float: out->value = float_bits(nums[0]); break;
    case StateValueKind::Bool: out->value = nums[0] != 0.0f; break;
    case StateValueKind::Matrix:
    case StateValueKind::Vector4:
    case StateValueKind::Vector3: break;  // the numbers are the value
    default:
      if (!(nums[0] >= 0.0f) || nums[0] > 4294967295.0f) return bad("value out of range");
      out->value = uint32_t(nums[0]);
      break;
  }
  return true;
}

bool Effect::compile_entry(const std::string& entry, const std::string& profile,
                           LoweredShader* out, Diagnostics& diags) const {
  const FunctionDecl* fn = nullptr;
  for (const FunctionDecl* f : ast_->functions)
    if (f->name == entry && f->body) {
      fn = f;
      break;
    }
  if (!fn) {
    diags.error("E4005", SourceLoc{}, "no function '" + entry + "' to compile as the entry point");
    return false;
  }
  auto holder = std::make_unique<Ast>();
  auto* call = holder->make<CallExpr>(fn->loc, entry);
  call->callee = const_cast<FunctionDecl*>(fn);
  auto* c = holder->make<CompileExpr>(fn->loc);
  c->profile = profile;
  c->call = call;
  entry_asts_.push_back(std::move(holder));
  return compile_shader(c, {}, false, out, diags);
}

bool Effect::compile_shader(const CompileExpr* target, const std::vector<std::string>& keep_outputs,
                            bool dump, LoweredShader* out, Diagnostics& diags) const {
  LowerOptions o;
  SourceLoc ploc = target->profile_loc.line ? target->profile_loc : target->loc;
  if (!parse_profile(target->profile, &o.profile)) {
    diags.error("E4006", ploc, "bad profile '" + target->profile + "'");
    return false;
  }
  if (o.profile.major > 3) {
    diags.error("E9003", ploc, "profile '" + target->profile + "' is beyond shader model 3 and not implemented");
    return false;
  }
  if (!target->call || !target->call->callee) {
    diags.error("E4005", target->loc, "shader target '" + (target->call ? target->call->name : std::string()) +
                                          "' is not a function");
    return false;
  }
  if (!check_profile_limits(*ast_, target->call->callee, o.profile, diags)) return false;
  o.keep_outputs = keep_outputs;
  o.dump = dump;
  for (const Expr* a : target->call->args) o.bound_args.push_back(a);
  o.uniform_value = [this](const VarDecl* v, std::vector<float>* vals) {
    const Parameter* p = parameter_of(v);
    if (!p) return false;
    *vals = p->value;
    return !vals->empty();
  };
  Diagnostics first;
  bool ok = lower_shader(*ast_, target->call->callee, o, out, first);
  bool divides_by_zero = false;
  for (const Diagnostic& d : first.all()) divides_by_zero |= d.code == "E5005";
  if (!ok && divides_by_zero) {
    // Is the zero the source's own, or the value of a uniform? Compile once with uniforms as
    // inputs (nothing of theirs folds); if the error goes away, specialise without it.
    LowerOptions unspecialised = o;
    unspecialised.uniform_inputs = true;
    unspecialised.uniform_value = nullptr;
    unspecialised.dump = false;
    LoweredShader probe;
    Diagnostics probe_diags;
    bool source_zero = false;
    lower_shader(*ast_, target->call->callee, unspecialised, &probe, probe_diags);
    for (const Diagnostic& d : probe_diags.all()) source_zero |= d.code == "E5005";
    if (!source_zero) {
      o.division_by_zero_is_error = false;
      *out = LoweredShader{};
      first = Diagnostics{};
      ok = lower_shader(*ast_, target->call->callee, o, out, first);
    }
  }
  for (const Diagnostic& d : first.all()) diags.report(d.severity, d.code, d.loc, d.message);
  return ok;
}

}  // namespace fxr::fx
