// Texture parameters to textures, sampler variables to sampler objects.
#include "texture/effect_textures.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>

#include "fx/lower.h"
#include "fx/state_table.h"
#include "texture/texture_io.h"

namespace fxr::texture {
namespace {

namespace fs = std::filesystem;
using fx::ExprKind;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(uint8_t(c)));
  return s;
}
bool iequals(const std::string& a, const std::string& b) { return lower(a) == lower(b); }
std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

bool is_texture_type(const fx::Type& t) {
  using O = fx::ObjectKind;
  return t.kind == fx::Type::Kind::Object && t.array_size == 0 &&
         (t.object == O::Texture || t.object == O::Texture1D || t.object == O::Texture2D ||
          t.object == O::Texture3D || t.object == O::TextureCube);
}

// ---- sampler states ------------------------------------------------------------------------

// Identifiers and '|' of a state value as text ("Linear", "RED|GREEN"), integers as numbers.
bool spell(const fx::Expr* e, std::string* text) {
  if (e->kind == ExprKind::Ident) {
    *text += static_cast<const fx::IdentExpr*>(e)->name;
    return true;
  }
  if (e->kind == ExprKind::Binary && static_cast<const fx::BinaryExpr*>(e)->op == fx::BinaryOp::BitOr) {
    auto* b = static_cast<const fx::BinaryExpr*>(e);
    if (!spell(b->lhs, text)) return false;
    *text += "|";
    return spell(b->rhs, text);
  }
  if (e->kind == ExprKind::Literal) {
    auto* l = static_cast<const fx::LiteralExpr*>(e);
    if (l->lit_type.kind == fx::Type::Kind::Scalar && l->lit_type.scalar != fx::ScalarKind::Float &&
        l->lit_type.scalar != fx::ScalarKind::Bool && l->value >= 0) {
      *text += std::to_string(uint64_t(l->value));
      return true;
    }
  }
  return false;
}

// The numbers of a constant expression whose identifiers are parameters.
bool constant(const fx::Effect& e, const fx::Expr* v, const fx::Type& want, std::vector<float>* out) {
  if (v->kind == ExprKind::Ident) {
    if (const fx::Parameter* p = e.find_parameter(static_cast<const fx::IdentExpr*>(v)->name)) {
      if (p->value.empty()) return false;
      *out = p->value;
      return true;
    }
  }
  auto lookup = [&e](const fx::VarDecl* d, std::vector<float>* o) {
    for (const fx::Parameter& q : e.parameters())
      if (q.decl == d) {
        *o = q.value;
        return !o->empty();
      }
    return false;
  };
  fx::Diagnostics quiet;
  return fx::eval_constant(e.ast(), v, want, out, lookup, quiet) && !out->empty();
}

uint32_t pack_color(const std::vector<float>& c) {
  auto b = [&](size_t i, float dflt) {
    float x = i < c.size() ? c[i] : dflt;
    x = x != x ? 0.0f : std::clamp(x, 0.0f, 1.0f);
    return uint32_t(x * 255.0f + 0.5f);
  };
  return b(3, 1.0f) << 24 | b(0, 0.0f) << 16 | b(1, 0.0f) << 8 | b(2, 0.0f);
}

// A state's value: the table's names (OR-able), integers, parameters, constant expressions.
// Float states give the float; the others an integer (as a double).
std::optional<double> state_number(const fx::Effect& e, const fx::StateInfo& info, const fx::Expr* v) {
  using K = fx::StateValueKind;
  std::string text;
  if (info.kind != K::Float && spell(v, &text))
    if (auto val = fx::parse_state_value_expr(info, text)) return double(*val);
  if (v->kind == ExprKind::Literal) {
    auto* l = static_cast<const fx::LiteralExpr*>(v);
    if (l->lit_type.kind == fx::Type::Kind::Scalar) return l->value;
  }
  std::vector<float> nums;
  if (info.kind == K::Color) {
    if (constant(e, v, fx::Type::vector_of(fx::ScalarKind::Float, 4), &nums) && nums.size() >= 3 &&
        !(v->kind == ExprKind::Ident && nums.size() == 1))
      return double(pack_color(nums));
    nums.clear();
  }
  if (!constant(e, v, fx::Type::scalar_of(fx::ScalarKind::Float), &nums)) return std::nullopt;
  return double(nums[0]);
}

uint32_t as_u32(double d) {
  if (!(d >= 0.0)) return 0;
  if (d > 4294967295.0) return 0xffffffffu;
  return uint32_t(d);
}

}  // namespace

bool parse_texture_override(const std::string& arg, TextureOverride* out) {
  size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= arg.size()) return false;
  out->name = arg.substr(0, eq);
  out->path = arg.substr(eq + 1);
  return true;
}

ResolvedSampler resolve_sampler(const fx::Effect& effect, const fx::VarDecl* sampler) {
  ResolvedSampler r;
  if (!sampler) return r;
  // A texture read by Load has a slot of its own (the texture variable stands for the
  // sampler): its texture is itself, with no sampler state.
  if (const fx::Parameter* p = effect.find_parameter(sampler->name);
      p && is_texture_type(p->type)) {
    r.texture = p;
    return r;
  }
  SamplerDesc& d = r.desc;
  for (const fx::StateAssignment* sa : sampler->sampler_states) {
    const fx::StateInfo* info = fx::find_state(sa->name, true);
    if (!info || !sa->value) continue;  // unknown states were reported by the effect
    if (info->kind == fx::StateValueKind::Texture) {
      const fx::Expr* v = sa->value;
      if (v->kind == ExprKind::Ident) {
        const fx::Parameter* p = effect.find_parameter(static_cast<const fx::IdentExpr*>(v)->name);
        r.texture = p && is_texture_type(p->type) ? p : nullptr;
      } else {
        r.texture = nullptr;  // NULL, or an array element (not supported)
      }
      continue;
    }
    std::optional<double> num = state_number(effect, *info, sa->value);
    if (!num) continue;
    if (info->cls == fx::StateClass::Other && std::strcmp(info->name, "Filter") == 0) {
      fx::FilterTriple f = fx::expand_filter(as_u32(*num));
      d.min_filter = filter_from_d3d(f.min);
      d.mag_filter = filter_from_d3d(f.mag);
      d.mip_filter = filter_from_d3d(f.mip);
      continue;
    }
    if (info->cls != fx::StateClass::Sampler) continue;
    const uint32_t u = as_u32(*num);
    switch (info->d3d_id) {  // D3DSAMPLERSTATETYPE
      case 1: d.address_u = address_from_d3d(u); break;
      case 2: d.address_v = address_from_d3d(u); break;
      case 3: d.address_w = address_from_d3d(u); break;
      case 4: d.border_color = u; break;
      case 5: d.mag_filter = filter_from_d3d(u); break;
      case 6: d.min_filter = filter_from_d3d(u); break;
      case 7: d.mip_filter = filter_from_d3d(u); break;
      case 8: d.mip_lod_bias = float(*num); break;
      case 9: d.max_mip_level = u; break;
      case 10: d.max_anisotropy = u; break;
      case 11: d.srgb_texture = *num != 0.0; break;
      default: break;  // ElementIndex, DMAPOffset: no effect on sampling
    }
  }
  return r;
}

// ---- where texels come from ----------------------------------------------------------------
namespace {

std::optional<TextureType> expected_type(const fx::Parameter& p) {
  using O = fx::ObjectKind;
  switch (p.type.object) {
    case O::Texture1D: case O::Texture2D: return TextureType::Tex2D;
    case O::Texture3D: return TextureType::Tex3D;
    case O::TextureCube: return TextureType::Cube;
    default: break;
  }
  for (const char* a : {"ResourceType", "TextureType"})
    if (const fx::AnnotationValue* v = p.annotation(a)) {
      std::string t = lower(v->text);
      if (t == "cube") return TextureType::Cube;
      if (t == "3d" || t == "volume") return TextureType::Tex3D;
      if (t == "2d" || t == "1d") return TextureType::Tex2D;
    }
  return std::nullopt;
}

const fx::AnnotationValue* resource_annotation(const fx::Parameter& p) {
  for (const char* a : {"ResourceName", "SasResourceAddress", "Name"})
    if (const fx::AnnotationValue* v = p.annotation(a); v && !v->text.empty()) return v;
  return nullptr;
}

bool inside(const fs::path& root, const fs::path& p) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (r->empty()) continue;  // a trailing separator
    if (q == p.end() || *r != *q) return false;
  }
  return true;
}

// `rel` below `root`, matching each missing component case-insensitively.
std::optional<fs::path> find_case_insensitive(const fs::path& root, const fs::path& rel) {
  fs::path cur = root;
  std::error_code ec;
  for (const fs::path& part : rel) {
    fs::path next = cur / part;
    if (fs::exists(next, ec)) {
      cur = next;
      continue;
    }
    bool found = false;
    for (const auto& ent : fs::directory_iterator(cur, ec)) {
      if (iequals(ent.path().filename().string(), part.string())) {
        cur = ent.path();
        found = true;
        break;
      }
    }
    if (!found) return std::nullopt;
  }
  return cur;
}

}  // namespace

bool EffectTextures::check_overrides(const fx::Effect& effect, const std::vector<TextureOverride>& overrides,
                                     fx::Diagnostics& diags) {
  bool ok = true;
  for (const TextureOverride& o : overrides) {
    const fx::Parameter* p = effect.find_parameter(o.name);
    if (p && (is_texture_type(p->type) || !p->decl->sampler_states.empty())) continue;
    std::string names;
    for (const fx::Parameter& q : effect.parameters())
      if (is_texture_type(q.type)) names += (names.empty() ? "" : ", ") + q.name;
    diags.error("E6023", {}, "--texture " + o.name + "=" + o.path + ": the effect has no texture parameter or sampler named " +
                                 in_quotes(o.name) + (names.empty() ? " (it has no texture parameters)" : " (it has: " + names + ")"));
    ok = false;
  }
  return ok;
}

std::shared_ptr<EffectTextures> EffectTextures::load(const fx::Effect& effect, const std::string& effect_path,
                                                     const std::vector<TextureOverride>& given,
                                                     fx::Diagnostics& diags) {
  const std::vector<TextureOverride>& overrides = given;  // later entries win
  if (!check_overrides(effect, overrides, diags)) return nullptr;
  auto out = std::make_shared<EffectTextures>();
  // Overrides by texture parameter (a sampler's name stands for its texture).
  std::map<const fx::Parameter*, std::string> forced;
  for (const TextureOverride& o : overrides) {
    const fx::Parameter* p = effect.find_parameter(o.name);
    if (!is_texture_type(p->type)) p = resolve_sampler(effect, p->decl).texture;
    if (p) forced[p] = o.path;
  }
  std::error_code ec;
  fs::path root;
  if (!effect_path.empty()) root = fs::weakly_canonical(fs::absolute(fs::path(effect_path), ec).parent_path(), ec);
  bool ok = true;
  for (const fx::Parameter& p : effect.parameters()) {
    if (!is_texture_type(p.type)) continue;
    std::optional<TextureType> want = expected_type(p);
    LoadRequest req;
    req.as_cube = want == TextureType::Cube;
    std::string file;
    fx::SourceLoc loc = p.decl->loc;
    if (auto it = forced.find(&p); it != forced.end()) {
      file = it->second;
    } else if (const fx::AnnotationValue* a = resource_annotation(p)) {
      loc = a->loc;
      std::string name = a->text;
      std::replace(name.begin(), name.end(), '\\', '/');
      if (root.empty()) {
        diags.error("E6020", loc, "texture " + in_quotes(p.name) + ": cannot resolve " + in_quotes(a->text) +
                                      ": the effect was not read from a file (give --texture " + p.name + "=FILE)");
        ok = false;
        continue;
      }
      fs::path cand = fs::path(name).is_absolute() ? fs::path(name) : root / fs::path(name);
      fs::path canon = fs::weakly_canonical(cand, ec);
      if (ec || !inside(root, canon)) {
        diags.error("E6021", loc, "texture " + in_quotes(p.name) + ": " + in_quotes(a->text) + " resolves to " +
                                      in_quotes(canon.string()) + ", outside the effect's folder " + in_quotes(root.string()) +
                                      "; textures are read only from there or from --texture files");
        ok = false;
        continue;
      }
      if (!fs::exists(canon, ec)) {
        if (auto ci = find_case_insensitive(root, canon.lexically_relative(root))) {
          canon = fs::weakly_canonical(*ci, ec);
          if (ec || !inside(root, canon)) {
            diags.error("E6021", loc, "texture " + in_quotes(p.name) + ": " + in_quotes(a->text) + " resolves to " +
                                          in_quotes(canon.string()) + ", outside the effect's folder " +
                                          in_quotes(root.string()));
            ok = false;
            continue;
          }
        }
      }
      file = canon.string();
    } else if (const fx::AnnotationValue* f = p.annotation("Function"); f && !f->text.empty()) {
      Texture t;
      if (!fill_from_function(effect, p, f->text, want.value_or(TextureType::Tex2D), &t, diags)) {
        ok = false;
        continue;
      }
      out->by_decl_[p.decl] = Entry{std::make_shared<const Texture>(std::move(t)), "function " + f->text};
      continue;
    } else {
      continue;  // no texels: render targets, textures the host sets, unbound ones
    }
    Texture t;
    std::string err;
    if (!load_texture_file(file, req, &t, &err)) {
      diags.error("E6020", loc, "texture " + in_quotes(p.name) + ": cannot read " + in_quotes(file) + ": " + err);
      ok = false;
      continue;
    }
    if (want && t.type != *want) {
      diags.error("E6022", loc, "texture " + in_quotes(p.name) + ": " + in_quotes(file) + " is a " + texture_type_name(t.type) +
                                    " texture, but the parameter is declared " + texture_type_name(*want));
      ok = false;
      continue;
    }
    out->by_decl_[p.decl] = Entry{std::make_shared<const Texture>(std::move(t)), file};
  }
  if (!ok) return nullptr;
  return out;
}

std::shared_ptr<const Texture> EffectTextures::texture(const fx::Parameter* p) const {
  if (!p) return nullptr;
  auto it = by_decl_.find(p->decl);
  return it == by_decl_.end() ? nullptr : it->second.tex;
}

void EffectTextures::set(const fx::Parameter* p, std::shared_ptr<const Texture> t) {
  by_decl_[p->decl] = Entry{std::move(t), "set by the host"};
}

std::string EffectTextures::source(const fx::Parameter* p) const {
  if (!p) return {};
  auto it = by_decl_.find(p->decl);
  return it == by_decl_.end() ? std::string() : it->second.source;
}

void EffectTextures::bind(const fx::Effect& effect, const fx::LoweredShader& shader, BoundSamplers* out,
                          fx::Diagnostics* warnings, const Written* written) const {
  out->owned.clear();
  out->table.assign(std::max<size_t>(shader.samplers.size(), shader.program.num_samplers), nullptr);
  for (size_t i = 0; i < shader.samplers.size(); ++i) {
    const fx::VarDecl* s = shader.samplers[i];
    ResolvedSampler rs = resolve_sampler(effect, s);
    std::shared_ptr<const Texture> tex;
    bool rendered = false;  // a render target's contents: changes from draw to draw
    if (written && rs.texture) {
      if (auto it = written->find(rs.texture->decl); it != written->end()) {
        tex = it->second;
        rendered = true;
      }
    }
    if (!rendered) tex = texture(rs.texture);
    auto warn_once = [&](const std::string& code, const std::string& msg) {
      std::lock_guard<std::mutex> lock(mu_);
      if (!warnings || std::find(warned_.begin(), warned_.end(), s) != warned_.end()) return;
      warned_.push_back(s);
      warnings->warning(code, s->loc, msg);
    };
    if (!tex) {
      warn_once("W6020", "sampler " + in_quotes(s->name) + " has no texture" +
                             (rs.texture ? " (parameter " + in_quotes(rs.texture->name) + " names no file)" : "") +
                             "; it returns (0, 0, 0, 1)");
      continue;
    }
    using O = fx::ObjectKind;
    O so = s->type.object;
    bool cube_s = so == O::SamplerCube, vol_s = so == O::Sampler3D, flat_s = so == O::Sampler1D || so == O::Sampler2D;
    if ((cube_s && tex->type != TextureType::Cube) || (vol_s && tex->type != TextureType::Tex3D) ||
        (flat_s && tex->type != TextureType::Tex2D))
      warn_once("W6021", "sampler " + in_quotes(s->name) + " (" + s->type.str() + ") samples the " +
                             texture_type_name(tex->type) + " texture " + in_quotes(rs.texture->name));
    if (rs.desc.srgb_texture && tex->srgb_readable && !tex->srgb_decoded && rendered) {
      tex = decode_srgb(tex);  // not cached: the cache is keyed by address, contents change
    } else if (rs.desc.srgb_texture && tex->srgb_readable && !tex->srgb_decoded) {
      std::lock_guard<std::mutex> lock(mu_);
      auto& dec = srgb_[tex.get()];
      if (!dec) dec = decode_srgb(tex);
      tex = dec;
    }
    out->owned.push_back(std::make_unique<TextureSampler>(tex, rs.desc));
    out->table[i] = out->owned.back().get();
  }
}

}  // namespace fxr::texture
