// The .shader_test runner (see shader_test.h for what counts as a block and how uniforms are
// bound).
#include "host/shader_test.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "fx/lower.h"
#include "fx/parser.h"
#include "fx/preprocessor.h"
#include "fx/sema.h"
#include "raster/pipeline.h"
#include "raster/targets.h"
#include "host/shader_test_format.h"

namespace fxr::host {

#include "host/shader_test_sampler.inc"

int ShaderTestResult::count(BlockStatus s) const {
  int n = 0;
  for (const ShaderTestBlock& b : blocks) n += b.status == s;
  return n;
}

namespace {

using fx::ShaderStage;
using namespace shader_test_format;

// ---- compiling one shader ---------------------------------------------------------------------
struct CompiledShader {
  std::shared_ptr<fx::SourceManager> sm;
  std::unique_ptr<fx::Ast> ast;
  std::vector<fx::PragmaDirective> pragmas;
  const fx::FunctionDecl* entry = nullptr;
  fx::LoweredShader ls;
  bool ok = false;
  std::string error;  // the first error, "line:col: Ecode: message"
};

std::string first_error(const fx::Diagnostics& d) {
  for (const fx::Diagnostic& e : d.all())
    if (e.severity == fx::Severity::Error)
      return "line " + std::to_string(e.loc.line) + ": " + e.code + ": " + e.message;
  return "error";
}

std::string reservation_error(const CompiledShader& c, ShaderStage stage);

// `backcompat`: fxc's /Gec (`options: backcompat`), which allows half uniforms.
std::unique_ptr<CompiledShader> compile_shader(const std::string& name, const std::string& source,
                                               int first_line, ShaderStage stage, double sm,
                                               bool backcompat) {
  auto c = std::make_unique<CompiledShader>();
  c->sm = std::make_shared<fx::SourceManager>();
  // Padded with newlines so that diagnostics give the .shader_test file's line numbers.
  uint32_t file = c->sm->add(name, std::string(size_t(std::max(first_line, 0)), '\n') + source);
  fx::Diagnostics diags;
  fx::TokenList toks = fx::preprocess(*c->sm, file, fx::PreprocessOptions{}, diags, &c->pragmas);
  c->ast = std::make_unique<fx::Ast>();
  if (!diags.has_errors()) fx::parse(toks, c->pragmas, *c->ast, diags);
  if (!diags.has_errors()) fx::check(*c->ast, diags);
  if (!diags.has_errors()) {
    for (const fx::FunctionDecl* f : c->ast->functions)
      if (f->name == "main" && f->body) {
        c->entry = f;
        break;
      }
    if (!c->entry) diags.error("E5001", fx::SourceLoc{file, uint32_t(first_line + 1), 1}, "no entry point 'main'");
  }
  fx::ShaderProfile profile;
  profile.stage = stage;
  profile.major = int(sm);
  profile.minor = 0;
  if (!diags.has_errors()) fx::check_profile_limits(*c->ast, c->entry, profile, diags);
  if (!diags.has_errors()) {
    fx::LowerOptions o;
    o.profile = profile;
    o.uniform_inputs = true;
    fx::lower_shader(*c->ast, c->entry, o, &c->ls, diags);
  }
  c->ok = !diags.has_errors();
  if (!c->ok) c->error = first_error(diags);
  if (c->ok) c->error = reservation_error(*c, stage);
  // fxc below shader model 6 rejects a half uniform unless in backward-compatibility mode
  // (half.shader_test).
  for (const fx::VarDecl* g : c->ast->globals)
    if (c->ok && c->error.empty() && !backcompat && !(g->storage & fx::kStatic) &&
        g->type.leaf().is_numeric() && g->type.scalar == fx::ScalarKind::Half)
      c->error = "line " + std::to_string(g->loc.line) + ": E5012: the uniform '" + g->name +
                 "' is half, which needs shader model 6 (or backcompat)";
  c->ok = c->error.empty();
  return c;
}

// ---- fxc's shader model 1-3 constant register allocation --------------------------------------
// Scalar k of a variable (row-major flattening) lives at register `reg` (relative to the
// variable's first) and component `comp`.
struct Slot {
  int reg, comp;
};

// Appends the slots of `t`'s scalars; returns the registers `t` occupies. Matrix packing is
// the type's (the parser applies row_major / column_major and `#pragma pack_matrix`, latent
// in typedefs and struct fields).
int layout(const fx::Type& t, std::vector<Slot>* out, int base) {
  if (t.array_size) {
    fx::Type e = t.element();
    int n = 0;
    for (int i = 0; i < t.array_size; ++i) n += layout(e, out, base + n);
    return n;
  }
  switch (t.kind) {
    case fx::Type::Kind::Struct: {
      int n = 0;
      for (const fx::FieldDecl& f : t.strct->fields) n += layout(f.type, out, base + n);
      return n;
    }
    case fx::Type::Kind::Matrix: {
      bool rm = t.row_major;
      for (int r = 0; r < t.rows; ++r)
        for (int c = 0; c < t.cols; ++c) out->push_back(rm ? Slot{base + r, c} : Slot{base + c, r});
      return rm ? t.rows : t.cols;
    }
    case fx::Type::Kind::Scalar:
    case fx::Type::Kind::Vector:
      for (int c = 0; c < t.cols; ++c) out->push_back(Slot{base, c});
      return 1;
    default:
      return 0;
  }
}

// Where each uniform scalar the shader reads is found in the float register file (index
// 4 * register + component).
struct ConstantMap {
  std::vector<int> input_float;  // per LoweredShader::uniforms entry
  std::string error;
};

// A small evaluator for the offsets fxc accepts in reservations: c0[1 + 1 * 2 * 0],
// c0[0.6 + 0.6] (truncated), c0[true + false * true], c2[-1].
class OffsetExpr {
 public:
  explicit OffsetExpr(const std::string& s) : s_(s) {}
  bool eval(double* out) {
    *out = sum();
    return ok_ && p_ == s_.size();
  }

 private:
  std::string s_;
  size_t p_ = 0;
  bool ok_ = true;
  double sum() {
    double v = product();
    while (p_ < s_.size() && (s_[p_] == '+' || s_[p_] == '-')) {
      char op = s_[p_++];
      double r = product();
      v = op == '+' ? v + r : v - r;
    }
    return v;
  }
  double product() {
    double v = atom();
    while (p_ < s_.size() && (s_[p_] == '*' || s_[p_] == '/')) {
      char op = s_[p_++];
      double r = atom();
      v = op == '*' ? v * r : (r != 0 ? v / r : 0);
    }
    return v;
  }
  double atom() {
    if (p_ < s_.size() && s_[p_] == '-') {
      ++p_;
      return -atom();
    }
    if (p_ < s_.size() && s_[p_] == '(') {
      ++p_;
      double v = sum();
      if (p_ < s_.size() && s_[p_] == ')') ++p_;
      else ok_ = false;
      return v;
    }
    if (s_.compare(p_, 4, "true") == 0) {
      p_ += 4;
      return 1;
    }
    if (s_.compare(p_, 5, "false") == 0) {
      p_ += 5;
      return 0;
    }
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(s_.substr(p_), &used);
    } catch (...) {
      ok_ = false;
    }
    p_ += used;
    return v;
  }
};

// The `register(cN)` reservation of `v` for this stage, or -1. `letter` is 'c' or 's'.
int reservation(const fx::VarDecl* v, ShaderStage stage, char letter) {
  std::string b = v->register_binding;
  if (b.empty()) return -1;
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : b) {
    if (ch == ',') {
      parts.push_back(cur);
      cur.clear();
    } else if (!std::isspace(static_cast<unsigned char>(ch))) {
      cur += char(std::tolower(static_cast<unsigned char>(ch)));
    }
  }
  parts.push_back(cur);
  if (parts.size() > 1) {
    const std::string& prof = parts[0];
    if ((stage == ShaderStage::Pixel) != (prof.rfind("ps", 0) == 0)) return -1;
  }
  const std::string& r = parts.back();
  if (r.empty() || r[0] != letter) return -1;
  size_t i = 1;
  int n = 0;
  while (i < r.size() && std::isdigit(static_cast<unsigned char>(r[i]))) n = n * 10 + (r[i++] - '0');
  if (i < r.size() && r[i] == '[' && r.back() == ']') {
    double off;
    if (!OffsetExpr(r.substr(i + 1, r.size() - i - 2)).eval(&off)) return -1;
    n += int(off);
    i = r.size();
  }
  return n >= 0 ? n : -1;  // trailing letters are accepted (c1manymanyletters is c1)
}

// fxc's shader model 1-3 checks of register() reservations (register-reservations-numeric
// .shader_test): a reservation is a letter and a number (none is 0, trailing letters are
// ignored, the number may be bracketed), a sampler or texture takes s or t, and two variables whose
// c reservations overlap over the registers they use are an error. "" when all is well.
std::string reservation_error(const CompiledShader& c, ShaderStage stage) {
  struct Used {
    const fx::VarDecl* v;
    int start, end;
  };
  std::vector<Used> used;
  auto add_used = [&](const fx::VarDecl* v) {
    int start = reservation(v, stage, 'c');
    if (start < 0) return;
    std::vector<Slot> slots;
    layout(v->type, &slots, 0);
    int end = start;
    for (const fx::UniformRead& u : c.ls.uniforms)
      if (u.var == v && u.component < int(slots.size()))
        end = std::max(end, start + slots[size_t(u.component)].reg + 1);
    if (end > start) used.push_back({v, start, end});
  };
  for (const fx::VarDecl* g : c.ast->globals) {
    if (g->register_binding.empty()) continue;
    std::string r;
    for (char ch : g->register_binding.substr(g->register_binding.rfind(',') + 1))
      if (!std::isspace(static_cast<unsigned char>(ch)))
        r += char(std::tolower(static_cast<unsigned char>(ch)));
    auto at = [&](const std::string& what) {
      return "line " + std::to_string(g->loc.line) + ": E5011: '" + g->name + "': " + what;
    };
    if (r.empty() || !std::isalpha(static_cast<unsigned char>(r[0])) ||
        (r.size() > 1 && !std::isdigit(static_cast<unsigned char>(r[1])) && r[1] != '['))
      return at("register(" + g->register_binding + ") is not a register");
    const fx::Type leaf = g->type.leaf();
    bool sampling = leaf.kind == fx::Type::Kind::Object && leaf.object >= fx::ObjectKind::Texture &&
                    leaf.object <= fx::ObjectKind::SamplerCube;
    if (sampling && r[0] != 's' && r[0] != 't')
      return at("a sampler or texture needs an s or t register");
    if (!(g->storage & fx::kStatic) && g->type.total_components() > 0) add_used(g);
  }
  for (size_t i = 0; i < used.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (used[i].start < used[j].end && used[j].start < used[i].end)
        return "line " + std::to_string(used[i].v->loc.line) + ": E5011: '" + used[i].v->name +
               "' and '" + used[j].v->name + "' are both read from the reserved registers c" +
               std::to_string(std::max(used[i].start, used[j].start));
  return {};
}

ConstantMap allocate_constants(const CompiledShader& c, ShaderStage stage) {
  ConstantMap m;
  struct Var {
    const fx::VarDecl* v;
    std::vector<Slot> slots;
    int declared = 0, used = 0, fixed = -1, start = -1;
  };
  std::vector<Var> vars;
  auto add = [&](const fx::VarDecl* v) {
    Var x{v, {}, 0, 0, -1, -1};
    x.declared = layout(v->type, &x.slots, 0);
    x.fixed = reservation(v, stage, 'c');
    vars.push_back(std::move(x));
  };
  for (const fx::VarDecl* g : c.ast->globals)
    if (!(g->storage & fx::kStatic) && g->type.total_components() > 0) add(g);
  for (const fx::VarDecl* p : c.entry->params)
    if ((p->storage & fx::kUniform) && p->type.total_components() > 0) add(p);
  for (const fx::UniformRead& u : c.ls.uniforms)
    for (Var& x : vars)
      if (x.v == u.var && u.component < int(x.slots.size()))
        x.used = std::max(x.used, x.slots[size_t(u.component)].reg + 1);
  std::vector<bool> taken(4096, false);
  auto fits = [&](int s, int n) {
    for (int r = s; r < s + n; ++r)
      if (r >= int(taken.size()) || taken[size_t(r)]) return false;
    return true;
  };
  for (Var& x : vars) {
    if (x.fixed < 0) continue;
    x.start = x.fixed;
    for (int r = x.fixed; r < x.fixed + x.declared && r < int(taken.size()); ++r) taken[size_t(r)] = true;
  }
  std::vector<Var*> order;
  for (Var& x : vars)
    if (x.fixed < 0 && x.used > 0) order.push_back(&x);
  std::stable_sort(order.begin(), order.end(), [](const Var* a, const Var* b) { return a->used > b->used; });
  for (Var* x : order) {
    int s = 0;
    while (!fits(s, x->used)) ++s;
    x->start = s;
    for (int r = s; r < s + x->used; ++r) taken[size_t(r)] = true;
  }
  for (const fx::UniformRead& u : c.ls.uniforms) {
    int f = -1;
    for (const Var& x : vars)
      if (x.v == u.var && x.start >= 0 && u.component < int(x.slots.size())) {
        const Slot& s = x.slots[size_t(u.component)];
        f = (x.start + s.reg) * 4 + s.comp;
      }
    if (f < 0) m.error = "uniform '" + u.var->name + "' has no constant register";
    m.input_float.push_back(f);
  }
  return m;
}

// The sampler register of each texture slot, by the same rules as constants: explicit
// register(sN) first (whole array reserved), then the others by decreasing used size (up to
// the last element read; sampler.shader_test: samA, samB[2], samC[3] reading samC[2] and
// samB[0] give samC s0-s2, samA s3, samB s4), ties in declaration order. A texture object
// combined with a sampler (`tex.Sample(sam, uv)`) is a sampler of its own, sized by the
// texture array and placed before the plain samplers (combined-samplers.shader_test).
// A texture read by Load has one block after all the samplers, shared by its Load and by
// every sampler combined with it: `Texture2D tex[2][2]; sampler sam;` reading
// tex[0][0].Load, tex2D(sam) and tex[1][1].Sample(sam) gives sam s0 and tex s1-s4
// (combined-samplers.shader_test:148, the one native result on this; derived, not documented).
std::vector<int> allocate_samplers(const CompiledShader& c, ShaderStage stage) {
  const fx::LoweredShader& ls = c.ls;
  struct Var {
    const fx::VarDecl* sampler;  // for a fetched texture's block: the texture
    int sampler_element;         // combined only
    const fx::VarDecl* texture;  // null: a plain sampler
    int used = 0, declared = 1, start = -1;
    bool fetched = false;  // the block of a texture read by Load
  };
  auto decl_index = [&](const fx::VarDecl* v) {
    auto it = std::find(c.ast->globals.begin(), c.ast->globals.end(), v);
    return int(it - c.ast->globals.begin());
  };
  auto texture_of = [&](size_t slot) -> const fx::VarDecl* {
    return slot < ls.sampler_textures.size() ? ls.sampler_textures[slot] : nullptr;
  };
  std::vector<const fx::VarDecl*> fetched;  // textures with a Load slot (sampler == texture)
  for (size_t i = 0; i < ls.samplers.size(); ++i)
    if (texture_of(i) && texture_of(i) == ls.samplers[i]) fetched.push_back(texture_of(i));
  auto is_fetched = [&](const fx::VarDecl* t) {
    return t && std::find(fetched.begin(), fetched.end(), t) != fetched.end();
  };
  struct Key {
    const fx::VarDecl* sampler;
    const fx::VarDecl* texture;
    int sampler_element;
  };
  auto key_of = [&](size_t slot) {
    const fx::VarDecl* tex = texture_of(slot);
    if (is_fetched(tex)) return Key{tex, tex, 0};
    int se = tex && slot < ls.sampler_elements.size() ? ls.sampler_elements[slot] : 0;
    return Key{ls.samplers[slot], tex, se};
  };
  std::vector<Var> vars;
  auto find = [&](size_t slot) -> Var* {
    const Key k = key_of(slot);
    for (Var& x : vars)
      if (x.sampler == k.sampler && x.texture == k.texture &&
          x.sampler_element == k.sampler_element)
        return &x;
    return nullptr;
  };
  for (size_t i = 0; i < ls.samplers.size(); ++i) {
    if (find(i)) continue;
    const Key k = key_of(i);
    Var x{k.sampler, k.sampler_element, k.texture, 0, 1, -1, is_fetched(k.texture)};
    x.declared = (k.texture ? k.texture : k.sampler)->type.leaf_count();
    vars.push_back(x);
  }
  // combined first, then plain; each in declaration order
  std::stable_sort(vars.begin(), vars.end(), [&](const Var& a, const Var& b) {
    if ((a.texture != nullptr) != (b.texture != nullptr)) return a.texture != nullptr;
    if (decl_index(a.sampler) != decl_index(b.sampler)) return decl_index(a.sampler) < decl_index(b.sampler);
    if (a.texture && decl_index(a.texture) != decl_index(b.texture)) return decl_index(a.texture) < decl_index(b.texture);
    return a.sampler_element < b.sampler_element;
  });
  auto element_of = [&](size_t slot) {
    bool combined = texture_of(slot) != nullptr;
    if (combined) return slot < ls.texture_elements.size() ? ls.texture_elements[slot] : 0;
    return slot < ls.sampler_elements.size() ? ls.sampler_elements[slot] : 0;
  };
  for (size_t i = 0; i < ls.samplers.size(); ++i) {
    Var* x = find(i);
    x->used = std::max(x->used, element_of(i) + 1);
  }
  std::vector<bool> taken(256, false);
  for (Var& x : vars) {
    int r = x.texture ? -1 : reservation(x.sampler, stage, 's');
    if (r < 0) continue;
    x.start = r;
    for (int i = r; i < r + x.declared && i < 256; ++i) taken[size_t(i)] = true;
  }
  std::vector<Var*> order;
  for (Var& x : vars)
    if (x.start < 0) order.push_back(&x);
  std::stable_sort(order.begin(), order.end(), [](const Var* a, const Var* b) {
    if (a->fetched != b->fetched) return b->fetched;
    return a->used > b->used;
  });
  for (Var* x : order) {
    int s = 0;
    for (;; ++s) {
      bool ok = true;
      for (int i = s; i < s + x->used; ++i)
        if (i >= 256 || taken[size_t(i)]) ok = false;
      if (ok || s >= 256) break;
    }
    x->start = s;
    for (int i = s; i < s + x->used && i < 256; ++i) taken[size_t(i)] = true;
  }
  std::vector<int> regs;
  for (size_t i = 0; i < ls.samplers.size(); ++i) regs.push_back(find(i)->start + element_of(i));
  return regs;
}

// ---- vertex data --------------------------------------------------------------------------------
struct LayoutElement {
  int slot = 0;
  int components = 4;
  std::string semantic;  // canonical: "TEXCOORD2"
};

int format_components(const std::string& f, bool* is_float) {
  *is_float = f.size() > 6 && f.compare(f.size() - 6, 6, "-float") == 0;
  int n = 0;
  for (const char* ch : {"r32", "g32", "b32", "a32"})
    if (f.find(ch) != std::string::npos) ++n;
  return n;
}

// ---- the runner ---------------------------------------------------------------------------------
constexpr int kConstantFloats = 4 * 256;

struct RenderTargetSlot {
  bool present = false;
  raster::RenderTarget rt;
};

class Runner {
 public:
  Runner(const std::string& name, const ShaderTestOptions& o)
      : name_(name), opts_(o), pipeline_(raster::PipelineConfig{o.threads, 64, false, o.isa}) {
    for (unsigned i = 0; i < pipeline_.threads(); ++i) machines_.push_back(std::make_unique<interp::Machine>(o.isa));
    constants_.assign(kConstantFloats, 0.0f);
    rts_[0].present = true;
    rts_[0].rt = raster::RenderTarget(640, 480, raster::ColorFormat::A32B32G32R32F);
    const float zero[4] = {0, 0, 0, 0};
    rts_[0].rt.clear(zero);
  }

  ShaderTestResult run(const std::string& text);

 private:
  std::string name_;
  ShaderTestOptions opts_;
  raster::Pipeline pipeline_;
  std::vector<std::unique_ptr<interp::Machine>> machines_;
  ShaderTestResult result_;

  // [require]
  double sm_min_ = 0, sm_max_ = 1e9;
  bool row_major_ = false;
  bool backcompat_ = false;
  std::string require_skip_;  // non-empty: blocks are skipped for this reason
  double sm_ = 2.0;

  // resources
  std::map<int, SamplerDesc> sampler_descs_;
  std::map<int, TextureDesc> textures_;
  RenderTargetSlot rts_[4];
  std::vector<LayoutElement> layout_;
  std::map<int, std::vector<float>> vbs_;

  // shaders: source, where it starts, and the compiled form for the current model
  struct ShaderSource {
    bool present = false;
    std::string text;
    int line = 0;
    bool expected_fail = false;
    std::unique_ptr<CompiledShader> compiled;
    double compiled_sm = 0;
  };
  ShaderSource vs_, ps_;

  // test state
  std::vector<float> constants_;
  raster::RasterState state_;
  float point_size_[3] = {1.0f, 1.0f, 64.0f};  // size, min, max
  bool point_sprite_ = false;

  void require(const Section& s);
  void shader(const Section& s, ShaderStage stage);
  void test(const Section& s);
  void add_block(const Section& s, BlockStatus st, std::string msg) {
    // A shader block samples when its own source does, a test block when its shaders do.
    bool textured = false;
    if (s.kind == "test") {
      textured = (vs_.present && samples_textures(vs_.text)) || (ps_.present && samples_textures(ps_.text));
    } else {
      std::string text;
      for (const Line& l : s.body) text += l.text + "\n";
      textured = samples_textures(text);
    }
    result_.blocks.push_back(ShaderTestBlock{s.line, s.header, st, std::move(msg), textured});
  }
  CompiledShader* compiled(ShaderSource& src, ShaderStage stage);
  // Runs one test line; returns false with *msg on failure, or sets *skip.
  bool directive(const std::string& line, std::string* msg, std::string* skip);
  bool draw(raster::Topology topo, const std::vector<LayoutElement>& layout,
            const std::map<int, std::vector<float>>& vbs, uint32_t count, std::string* msg);
  bool probe(std::string rest, std::string* msg);
  void parse_sampler(const Section& s);
  bool parse_texture(const Section& s, std::string* err);
};

void Runner::require(const Section& s) {
  sm_min_ = 0;
  sm_max_ = 1e9;
  row_major_ = false;
  backcompat_ = false;
  require_skip_.clear();
  for (const Line& l : s.body) {
    std::string t = trim(l.text);
    if (t.empty()) continue;
    std::string r = t;
    if (take(&r, "shader model")) {
      r = trim(r);
      bool ge = starts_with(r, ">=");
      bool lt = starts_with(r, "<");
      double v = std::atof(r.c_str() + (ge ? 2 : 1));
      if (ge) sm_min_ = std::max(sm_min_, v);
      else if (lt) sm_max_ = std::min(sm_max_, v);
      continue;
    }
    if (take(&r, "options:")) {
      // Both given: column-major wins, as with fxc's /Zpc /Zpr (majority-pragma.shader_test).
      bool row = false, column = false;
      for (const std::string& w : split_ws(r)) {
        row |= w == "row-major";
        column |= w == "column-major";
      }
      row_major_ = row && !column;
      for (const std::string& w : split_ws(r)) backcompat_ |= w == "backcompat";
      continue;
    }
    // Capabilities this runner provides: point sizes and sprites (points are drawn as
    // squares of two triangles).
    if (t == "point-size") continue;
    if (require_skip_.empty()) require_skip_ = "needs capability '" + t + "'";
  }
  double sm = std::max(2.0, sm_min_ <= 2.0 ? 2.0 : (sm_min_ <= 3.0 ? 3.0 : sm_min_));
  if (sm_min_ > 3.0 || sm >= sm_max_) {
    if (require_skip_.empty()) {
      char buf[96];
      if (sm_min_ > 3.0) std::snprintf(buf, sizeof buf, "needs shader model >= %.1f", sm_min_);
      else std::snprintf(buf, sizeof buf, "needs shader model < %.1f", sm_max_);
      require_skip_ = buf;
    }
  } else {
    sm_ = sm;
  }
}

CompiledShader* Runner::compiled(ShaderSource& src, ShaderStage stage) {
  if (!src.compiled || src.compiled_sm != sm_) {
    // `options: row-major` is the compiler's default packing: the same as a pack_matrix
    // pragma before the source (on the padding line, so line numbers are kept).
    std::string text = src.text;
    int line = src.line;
    if (row_major_ && line > 0) {
      text = "#pragma pack_matrix(row_major)\n" + text;
      --line;
    }
    src.compiled = compile_shader(name_, text, line, stage, sm_, backcompat_);
    src.compiled_sm = sm_;
  }
  return src.compiled.get();
}

void Runner::shader(const Section& s, ShaderStage stage) {
  ShaderSource& src = stage == ShaderStage::Pixel ? ps_ : vs_;
  src.present = true;
  src.text.clear();
  for (const Line& l : s.body) src.text += l.text + "\n";
  src.line = s.body.empty() ? s.line : s.body.front().number - 1;
  src.compiled.reset();
  src.expected_fail = false;
  if (!require_skip_.empty()) {
    src.present = false;
    add_block(s, BlockStatus::Skipped, require_skip_);
    return;
  }
  for (const std::string& q : s.quals)
    if (q.find("-hex") != std::string::npos) {
      src.present = false;
      add_block(s, BlockStatus::Skipped, "precompiled " + q + " shader (fxr compiles HLSL source)");
      return;
    }
  src.expected_fail = has_qualifier(s.quals, "fail", sm_);
  CompiledShader* c = compiled(src, stage);
  if (src.expected_fail) {
    if (c->ok) add_block(s, BlockStatus::Failed, "compiled, but the shader must be rejected");
    else add_block(s, BlockStatus::Passed, {});
  } else {
    if (c->ok) add_block(s, BlockStatus::Passed, {});
    else add_block(s, BlockStatus::Failed, "compile error: " + c->error);
  }
}

void Runner::parse_sampler(const Section& s) {
  SamplerDesc d;
  for (const Line& l : s.body) {
    std::vector<std::string> w = split_ws(l.text);
    if (w.empty()) continue;
    if (w[0] == "filter") {
      Filter* f[3] = {&d.min, &d.mag, &d.mip};
      for (size_t i = 1; i < w.size() && i <= 3; ++i)
        *f[i - 1] = w[i] == "linear" ? Filter::Linear : w[i] == "none" ? Filter::None : Filter::Point;
    } else if (w[0] == "address") {
      for (size_t i = 1; i < w.size() && i <= 3; ++i) {
        const std::string& a = w[i];
        d.address[i - 1] = a == "wrap" ? Address::Wrap : a == "mirror" ? Address::Mirror
                           : a == "border" ? Address::Border : a == "mirror_once" ? Address::MirrorOnce
                                                                                   : Address::Clamp;
      }
    } else if (w[0] == "border") {
      for (size_t i = 1; i < w.size() && i <= 4; ++i) d.border[i - 1] = float(std::atof(w[i].c_str()));
    }
  }
  sampler_descs_[s.index] = d;
}

bool Runner::parse_texture(const Section& s, std::string* err) {
  TextureDesc t;
  std::vector<float> values;
  bool float_format = true;
  for (const Line& l : s.body) {
    std::string r = trim(l.text);
    if (r.empty()) continue;
    if (take(&r, "size")) {
      std::string inner = r;
      for (char& ch : inner)
        if (ch == '(' || ch == ')' || ch == ',') ch = ' ';
      std::vector<std::string> w = split_ws(inner);
      if (w.empty()) continue;
      if (w[0] == "2d") t.dim = interp::TexDim::Tex2D;
      else if (w[0] == "3d") t.dim = interp::TexDim::Tex3D;
      else if (w[0] == "cube") t.dim = interp::TexDim::Cube;
      else if (w[0] == "1d") t.dim = interp::TexDim::Tex1D;
      else {
        *err = "texture dimension '" + w[0] + "'";
        return false;
      }
      t.width = w.size() > 1 ? std::atoi(w[1].c_str()) : 1;
      t.height = t.dim == interp::TexDim::Cube ? t.width : (w.size() > 2 ? std::atoi(w[2].c_str()) : 1);
      t.depth = w.size() > 3 ? std::atoi(w[3].c_str()) : 1;
      continue;
    }
    if (take(&r, "levels")) {
      t.levels = std::max(1, std::atoi(r.c_str()));
      continue;
    }
    if (take(&r, "format")) {
      float_format = trim(r).find("float") != std::string::npos;
      continue;
    }
    for (const std::string& w : split_ws(r)) values.push_back(float(std::strtod(w.c_str(), nullptr)));
  }
  if (!float_format) {
    *err = "non-float texture format";
    return false;
  }
  size_t off = 0;
  for (int lv = 0; lv < t.levels; ++lv) {
    size_t n = t.level_texels(lv) * 4;
    std::vector<float> d(n, 0.0f);
    for (size_t i = 0; i < n && off + i < values.size(); ++i) d[i] = values[off + i];
    off += n;
    t.data.push_back(std::move(d));
  }
  textures_[s.index] = std::move(t);
  return true;
}

// ---- probes: ULP comparison exactly as vkd3d's compare_float -----------------------------------
bool within_ulps(float got, float want, unsigned ulps) {
  int32_t x, y;
  std::memcpy(&x, &got, 4);
  std::memcpy(&y, &want, 4);
  int64_t a = x < 0 ? int64_t(INT32_MIN) - x : x;
  int64_t b = y < 0 ? int64_t(INT32_MIN) - y : y;
  return std::llabs(a - b) <= int64_t(ulps);
}

bool Runner::probe(std::string r, std::string* msg) {
  const std::string whole = "probe" + r;
  int rt_index = 0;
  if (take(&r, "uav")) {
    *msg = "unsupported: UAV probes";
    return false;
  }
  if (take(&r, "rtv")) {
    r = trim(r);
    rt_index = std::atoi(r.c_str());
    size_t open = r.find('(');
    r = open == std::string::npos ? r : r.substr(open);
  }
  r = trim(r);
  int left = 0, top = 0, right = 0, bottom = 0, len = 0;
  if (std::sscanf(r.c_str(), " ( %d , %d , %d , %d )%n", &left, &top, &right, &bottom, &len) == 4) {
  } else if (std::sscanf(r.c_str(), " ( %d , %d )%n", &left, &top, &len) == 2) {
    right = left + 1;
    bottom = top + 1;
  } else {
    *msg = "bad probe: " + whole;
    return false;
  }
  r = trim(r.substr(size_t(len)));
  int n = 4;
  bool bits = false;
  if (take(&r, "rgba")) n = 4;
  else if (take(&r, "rgb")) n = 3;
  else if (take(&r, "rg")) n = 2;
  else if (take(&r, "r")) n = 1;
  else if (take(&r, "f32")) n = -1;
  else if (take(&r, "i32") || take(&r, "u32")) n = -1, bits = true;
  else {
    *msg = "unsupported probe format: " + whole;
    return false;
  }
  r = trim(r);
  size_t open = r.find('('), close = r.find(')');
  if (open == std::string::npos || close == std::string::npos) {
    *msg = "bad probe: " + whole;
    return false;
  }
  std::string inner = r.substr(open + 1, close - open - 1);
  for (char& ch : inner)
    if (ch == ',') ch = ' ';
  std::vector<std::string> vals = split_ws(inner);
  if (n < 0) n = int(vals.size());
  if (int(vals.size()) < n || n > 4) {
    *msg = "bad probe: " + whole;
    return false;
  }
  float want[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    if (bits) {
      long long v = std::strtoll(vals[size_t(i)].c_str(), nullptr, 0);
      uint32_t u = uint32_t(v);
      std::memcpy(&want[i], &u, 4);
    } else {
      want[i] = float(std::strtod(vals[size_t(i)].c_str(), nullptr));
    }
  }
  unsigned ulps = unsigned(std::strtoul(trim(r.substr(close + 1)).c_str(), nullptr, 10));
  if (rt_index < 0 || rt_index > 3 || !rts_[rt_index].present) {
    *msg = "probe of a render target that does not exist: " + whole;
    return false;
  }
  const raster::RenderTarget& rt = rts_[rt_index].rt;
  for (int y = top; y < bottom; ++y)
    for (int x = left; x < right; ++x) {
      if (x < 0 || y < 0 || x >= rt.width || y >= rt.height) continue;
      float got[4];
      rt.read(x, y, got);
      for (int i = 0; i < n; ++i) {
        bool ok = bits ? std::memcmp(&got[i], &want[i], 4) == 0 : within_ulps(got[i], want[i], ulps);
        if (ok) continue;
        std::string g, w;
        for (int k = 0; k < n; ++k) {
          g += (k ? ", " : "") + fmt_float(got[k]);
          w += (k ? ", " : "") + fmt_float(want[k]);
        }
        *msg = trim(whole) + ": expected (" + w + ") got (" + g + ") at (" + std::to_string(x) + ", " +
               std::to_string(y) + ")";
        return false;
      }
    }
  return true;
}

raster::Cmp parse_cmp(const std::string& s, bool* ok) {
  *ok = true;
  if (s == "never") return raster::Cmp::Never;
  if (s == "less") return raster::Cmp::Less;
  if (s == "equal") return raster::Cmp::Equal;
  if (s == "less equal") return raster::Cmp::LessEqual;
  if (s == "greater") return raster::Cmp::Greater;
  if (s == "not equal") return raster::Cmp::NotEqual;
  if (s == "greater equal") return raster::Cmp::GreaterEqual;
  if (s == "always") return raster::Cmp::Always;
  *ok = false;
  return raster::Cmp::Always;
}

bool Runner::directive(const std::string& line0, std::string* msg, std::string* skip) {
  std::string r = trim(line0);
  // Prefixes: todo(...) / bug(...) are vkd3d's own failures; if(...) gates the line.
  for (;;) {
    bool again = false;
    for (const char* p : {"todo", "bug", "if"}) {
      std::string t = r;
      if (!take(&t, p)) continue;
      t = trim(t);
      std::string cond;
      if (!t.empty() && t[0] == '(') {
        int depth = 0;
        size_t i = 0;
        for (; i < t.size(); ++i) {
          if (t[i] == '(') ++depth;
          if (t[i] == ')' && --depth == 0) break;
        }
        cond = t.substr(1, i - 1);
        t = trim(t.substr(std::min(i + 1, t.size())));
      }
      if (std::strcmp(p, "if") == 0 && !condition_holds(cond, sm_)) return true;
      r = t;
      again = true;
    }
    if (!again) break;
  }
  if (r.empty()) return true;
  std::string t = r;
  if (take(&t, "draw")) {
    t = trim(t);
    if (take(&t, "quad")) {
      std::vector<LayoutElement> layout = {LayoutElement{0, 2, "POSITION0"}};
      std::map<int, std::vector<float>> vb = {{0, {-2.0f, -2.0f, -2.0f, 4.0f, 4.0f, -2.0f}}};
      return draw(raster::Topology::TriangleList, layout, vb, 3, msg);
    }
    raster::Topology topo;
    if (take(&t, "triangle list")) topo = raster::Topology::TriangleList;
    else if (take(&t, "triangle strip")) topo = raster::Topology::TriangleStrip;
    else if (take(&t, "point list")) topo = raster::Topology::PointList;
    else if (take(&t, "line list")) topo = raster::Topology::LineList;
    else if (take(&t, "line strip")) topo = raster::Topology::LineStrip;
    else {
      *skip = "unsupported directive '" + r + "'";
      return true;
    }
    return draw(topo, layout_, vbs_, uint32_t(std::atoi(trim(t).c_str())), msg);
  }
  if (take(&t, "probe")) return probe(t, msg);
  if (take(&t, "uniform")) {
    std::vector<std::string> w = split_ws(t);
    if (w.size() < 2) {
      *msg = "bad uniform line: " + r;
      return false;
    }
    int off = std::atoi(w[0].c_str());
    const std::string& type = w[1];
    size_t n = w.size() - 2;
    auto put = [&](int at, uint32_t bits) {
      if (at >= 0 && at < kConstantFloats) std::memcpy(&constants_[size_t(at)], &bits, 4);
    };
    for (size_t i = 0; i < n; ++i) {
      const std::string& v = w[i + 2];
      if (type.rfind("float", 0) == 0 || type.rfind("half", 0) == 0) {
        float f = float(std::strtod(v.c_str(), nullptr));
        uint32_t u;
        std::memcpy(&u, &f, 4);
        put(off + int(i), u);
      } else if (type.rfind("int", 0) == 0 || type.rfind("uint", 0) == 0) {
        long long x = type[0] == 'u' ? (long long)std::strtoull(v.c_str(), nullptr, 0) : std::strtoll(v.c_str(), nullptr, 0);
        put(off + int(i), uint32_t(x));
      } else if (type.rfind("double", 0) == 0) {
        double d = std::strtod(v.c_str(), nullptr);
        uint64_t u;
        std::memcpy(&u, &d, 8);
        put(off + 2 * int(i), uint32_t(u));
        put(off + 2 * int(i) + 1, uint32_t(u >> 32));
      } else {
        *msg = "bad uniform type: " + r;
        return false;
      }
    }
    return true;
  }
  if (take(&t, "clear")) {
    t = trim(t);
    if (take(&t, "rtv")) {
      std::vector<std::string> w = split_ws(t);
      int i = w.empty() ? 0 : std::atoi(w[0].c_str());
      float c[4] = {0, 0, 0, 0};
      for (size_t k = 1; k < w.size() && k <= 4; ++k) c[k - 1] = float(std::strtod(w[k].c_str(), nullptr));
      if (i >= 0 && i < 4 && rts_[i].present) rts_[i].rt.clear(c);
      return true;
    }
    *skip = "unsupported directive '" + r + "'";
    return true;
  }
  if (take(&t, "alpha test")) {
    std::string s = trim(t);
    // "<func> [ref]": the function may be two words
    std::vector<std::string> w = split_ws(s);
    std::string func;
    float ref = 0;
    for (const std::string& x : w) {
      if (std::isdigit(static_cast<unsigned char>(x[0])) || x[0] == '.' || x[0] == '-') ref = float(std::atof(x.c_str()));
      else func += (func.empty() ? "" : " ") + x;
    }
    bool ok;
    state_.alpha_func = parse_cmp(func, &ok);
    if (!ok) {
      *msg = "bad alpha test: " + r;
      return false;
    }
    state_.alpha_test_enable = true;
    float q = std::round(std::min(std::max(ref, 0.0f), 1.0f) * 255.0f);
    state_.alpha_ref = uint32_t(q);
    return true;
  }
  if (take(&t, "point-size")) {
    std::vector<std::string> w = split_ws(t);
    for (size_t k = 0; k < w.size() && k < 3; ++k) point_size_[k] = float(std::atof(w[k].c_str()));
    return true;
  }
  if (take(&t, "point-sprite")) {
    point_sprite_ = trim(t) == "on";
    return true;
  }
  if (take(&t, "shade mode")) {
    state_.shade_mode = trim(t) == "flat" ? raster::ShadeMode::Flat : raster::ShadeMode::Gouraud;
    return true;
  }
  if (take(&t, "clip-plane")) {
    std::vector<std::string> w = split_ws(t);
    if (w.size() >= 2 && w[1] == "disable") {
      state_.clip_plane_enable &= ~(1u << std::atoi(w[0].c_str()));
      return true;
    }
    if (w.size() < 5) {
      *msg = "bad clip-plane: " + r;
      return false;
    }
    int i = std::atoi(w[0].c_str());
    if (i < 0 || i > 5) return false;
    for (int k = 0; k < 4; ++k) state_.clip_planes[i][k] = float(std::atof(w[size_t(k) + 1].c_str()));
    state_.clip_plane_enable |= 1u << i;
    return true;
  }
  *skip = "unsupported directive '" + r + "'";
  return true;
}

bool Runner::draw(raster::Topology topo, const std::vector<LayoutElement>& layout,
                  const std::map<int, std::vector<float>>& vbs, uint32_t count, std::string* msg) {
  if (!ps_.present) {
    *msg = "draw without a pixel shader";
    return false;
  }
  CompiledShader* ps = compiled(ps_, ShaderStage::Pixel);
  if (!ps->ok) {
    *msg = "pixel shader does not compile: " + ps->error;
    return false;
  }
  ShaderSource default_vs;
  ShaderSource* vsrc = &vs_;
  if (!vs_.present) {
    default_vs.present = true;
    default_vs.text = "float4 main(float4 pos : position) : position { return pos; }\n";
    vsrc = &default_vs;
  }
  CompiledShader* vs = compiled(*vsrc, ShaderStage::Vertex);
  if (!vs->ok) {
    *msg = "vertex shader does not compile: " + vs->error;
    return false;
  }
  ConstantMap vcm = allocate_constants(*vs, ShaderStage::Vertex);
  ConstantMap pcm = allocate_constants(*ps, ShaderStage::Pixel);
  if (!vcm.error.empty() || !pcm.error.empty()) {
    *msg = vcm.error.empty() ? pcm.error : vcm.error;
    return false;
  }
  const fx::LoweredShader& vls = vs->ls;
  const fx::LoweredShader& pls = ps->ls;

  // ---- vertex stage (on this thread) ----
  std::map<int, int> strides;
  for (const LayoutElement& e : layout) strides[e.slot] += e.components;
  struct Fetch {
    const float* data = nullptr;
    int stride = 0, offset = 0, components = 0, comp = 0;
    size_t size = 0;
    float constant = 0;
  };
  const size_t nin = vls.program.input_regs.size();
  std::vector<Fetch> fetch(nin);
  for (const fx::ShaderSignatureEntry& e : vls.inputs) {
    int offset = 0;
    const LayoutElement* found = nullptr;
    for (const LayoutElement& le : layout) {
      if (le.semantic == e.semantic) {
        found = &le;
        break;
      }
    }
    if (found) {
      for (const LayoutElement& le : layout) {
        if (&le == found) break;
        if (le.slot == found->slot) offset += le.components;
      }
    }
    for (int c = 0; c < e.components; ++c) {
      Fetch& f = fetch[size_t(e.first + c)];
      f.comp = e.component + c;
      f.constant = f.comp == 3 ? 1.0f : 0.0f;
      if (!found) continue;
      auto it = vbs.find(found->slot);
      if (it == vbs.end()) continue;
      f.data = it->second.data();
      f.size = it->second.size();
      f.stride = strides[found->slot];
      f.offset = offset;
      f.components = found->components;
    }
  }
  for (size_t i = 0; i < vls.uniforms.size(); ++i) {
    Fetch& f = fetch[size_t(vls.uniforms[i].input)];
    f.constant = constants_[size_t(vcm.input_float[i])];
  }
  raster::ShadedVertices sv;
  sv.count = count;
  int pos_first = -1;
  std::vector<int> varying_first(vls.outputs.size(), -1);
  uint32_t nvary = 0;
  for (size_t o = 0; o < vls.outputs.size(); ++o) {
    if (vls.outputs[o].semantic == "POSITION0") {
      pos_first = vls.outputs[o].first;
      continue;
    }
    varying_first[o] = int(nvary);
    nvary += uint32_t(vls.outputs[o].components);
  }
  if (pos_first < 0) {
    *msg = "vertex shader writes no position";
    return false;
  }
  if (nvary > uint32_t(raster::kMaxVaryings)) {
    *msg = "too many varyings";
    return false;
  }
  sv.num_varyings = nvary;
  sv.position.assign(size_t(count) * 4, 0.0f);
  sv.varyings.assign(size_t(count) * nvary, 0.0f);
  std::vector<float> in(std::max<size_t>(nin, 1) * interp::kMaxLanes);
  std::vector<const float*> ptrs(std::max<size_t>(nin, 1));
  for (size_t i = 0; i < nin; ++i) ptrs[i] = &in[i * interp::kMaxLanes];
  interp::Machine& m0 = *machines_[0];
  for (uint32_t b0 = 0; b0 < count; b0 += interp::kMaxLanes) {
    int lanes = int(std::min<uint32_t>(interp::kMaxLanes, count - b0));
    for (size_t i = 0; i < nin; ++i) {
      const Fetch& f = fetch[i];
      for (int l = 0; l < interp::kMaxLanes; ++l) {
        float v = f.constant;
        size_t at = (size_t(b0) + size_t(l)) * size_t(f.stride) + size_t(f.offset) + size_t(f.comp);
        if (l < lanes && f.data && f.comp < f.components && at < f.size) v = f.data[at];
        in[i * interp::kMaxLanes + size_t(l)] = v;
      }
    }
    uint64_t live = ~uint64_t(0);
    m0.run(vls.program, ptrs.data(), lanes, &live);
    for (int l = 0; l < lanes; ++l) {
      for (int c = 0; c < 4; ++c) sv.position[(b0 + size_t(l)) * 4 + size_t(c)] = m0.output(vls.program, size_t(pos_first + c))[l];
      for (size_t o = 0; o < vls.outputs.size(); ++o) {
        if (varying_first[o] < 0) continue;
        for (int c = 0; c < vls.outputs[o].components; ++c)
          sv.varyings[(b0 + size_t(l)) * nvary + size_t(varying_first[o] + c)] =
              m0.output(vls.program, size_t(vls.outputs[o].first + c))[l];
      }
    }
  }

  // ---- points: squares of `size` pixels centred on the vertex (D3D9 point sprites) ----
  if (topo == raster::Topology::PointList) {
    int psize = -1;
    std::vector<int> texcoords;
    for (size_t o = 0; o < vls.outputs.size(); ++o) {
      if (vls.outputs[o].semantic == "PSIZE0") psize = varying_first[o];
      if (vls.outputs[o].semantic.rfind("TEXCOORD", 0) == 0 && vls.outputs[o].components >= 2)
        texcoords.push_back(varying_first[o]);
    }
    const raster::RenderTarget& rt0 = rts_[0].rt;
    raster::ShadedVertices quads;
    quads.count = count * 6;
    quads.num_varyings = nvary;
    quads.position.reserve(size_t(quads.count) * 4);
    quads.varyings.reserve(size_t(quads.count) * nvary);
    static const float kCorner[6][2] = {{-1, -1}, {1, -1}, {-1, 1}, {1, -1}, {1, 1}, {-1, 1}};
    for (uint32_t v = 0; v < count; ++v) {
      const float* p = &sv.position[size_t(v) * 4];
      const float* var = nvary ? &sv.varyings[size_t(v) * nvary] : nullptr;
      float size = psize >= 0 ? var[psize] : point_size_[0];
      size = std::min(std::max(size, point_size_[1]), point_size_[2]);
      float hx = size / float(rt0.width) * p[3], hy = size / float(rt0.height) * p[3];
      for (const auto& c : kCorner) {  // (-1, -1) is the top-left corner
        quads.position.insert(quads.position.end(), {p[0] + c[0] * hx, p[1] - c[1] * hy, p[2], p[3]});
        size_t at = quads.varyings.size();
        if (nvary) quads.varyings.insert(quads.varyings.end(), var, var + nvary);
        if (point_sprite_)
          for (int t : texcoords) {
            quads.varyings[at + size_t(t)] = c[0] > 0 ? 1.0f : 0.0f;
            quads.varyings[at + size_t(t) + 1] = c[1] > 0 ? 1.0f : 0.0f;
          }
      }
    }
    sv = std::move(quads);
    count = sv.count;
    topo = raster::Topology::TriangleList;
  }

  // ---- link: pixel shader inputs ----
  raster::PixelShader pshader;
  pshader.inputs.resize(pls.program.input_regs.size());
  for (const fx::ShaderSignatureEntry& e : pls.inputs) {
    for (int c = 0; c < e.components; ++c) {
      raster::PixelInput pi;
      int comp = e.component + c;
      bool colour = e.semantic.rfind("COLOR", 0) == 0;
      if (e.semantic == "VPOS0" || e.semantic == "POSITION0") {
        pi.source = comp == 0 ? raster::InputSource::VPosX : comp == 1 ? raster::InputSource::VPosY
                                                                      : raster::InputSource::Constant;
        pi.constant = comp == 3 ? 1.0f : 0.0f;
      } else if (e.semantic == "VFACE0") {
        pi.source = raster::InputSource::VFace;
      } else {
        // Not written by the vertex shader: colours read 1 (ps_2_0 gives white), others 0.
        pi.source = raster::InputSource::Constant;
        pi.constant = colour ? 1.0f : (comp == 3 ? 1.0f : 0.0f);
        for (size_t o = 0; o < vls.outputs.size(); ++o) {
          const fx::ShaderSignatureEntry& out = vls.outputs[o];
          if (varying_first[o] < 0 || out.semantic != e.semantic) continue;
          int oc = comp - out.component;
          if (oc < 0 || oc >= out.components) continue;
          bool flat = state_.shade_mode == raster::ShadeMode::Flat && colour;
          pi.source = flat ? raster::InputSource::Flat : raster::InputSource::Varying;
          pi.varying = uint16_t(varying_first[o] + oc);
        }
      }
      pshader.inputs[size_t(e.first + c)] = pi;
    }
  }
  for (size_t i = 0; i < pls.uniforms.size(); ++i) {
    raster::PixelInput pi;
    pi.source = raster::InputSource::Constant;
    pi.constant = constants_[size_t(pcm.input_float[i])];
    pshader.inputs[size_t(pls.uniforms[i].input)] = pi;
  }
  // samplers
  std::vector<int> sreg = allocate_samplers(*ps, ShaderStage::Pixel);
  std::vector<std::unique_ptr<TestSampler>> samplers;
  std::vector<const interp::Sampler*> sptr;
  for (int r : sreg) {
    auto t = textures_.find(r);
    if (r < 0 || t == textures_.end()) {
      sptr.push_back(nullptr);
      continue;
    }
    SamplerDesc d;
    if (auto s = sampler_descs_.find(r); s != sampler_descs_.end()) d = s->second;
    samplers.push_back(std::make_unique<TestSampler>(&t->second, d));
    sptr.push_back(samplers.back().get());
  }
  std::vector<int> colour_first(4, -1), colour_count(4, 0);
  int depth_out = -1;
  for (const fx::ShaderSignatureEntry& o : pls.outputs) {
    if (o.semantic.rfind("COLOR", 0) == 0) {
      int n = std::atoi(o.semantic.c_str() + 5);
      if (n >= 0 && n < 4) {
        colour_first[size_t(n)] = o.first;
        colour_count[size_t(n)] = o.components;
      }
    } else if (o.semantic == "DEPTH0") {
      depth_out = o.first;
    }
  }
  raster::RasterState state = state_;
  state.cull_mode = raster::Cull::None;
  state.z_enable = false;
  state.z_write_enable = false;
  const interp::Program* prog = &pls.program;
  for (int target = 0; target < 4; ++target) {
    if (colour_first[size_t(target)] < 0 || !rts_[target].present) continue;
    int cf = colour_first[size_t(target)], cc = colour_count[size_t(target)];
    pshader.num_targets = 1;
    pshader.writes_depth = depth_out >= 0;
    pshader.may_discard = prog->uses_kill;
    pshader.run = [this, prog, cf, cc, depth_out, &sptr](raster::PixelBatch& b, unsigned worker) {
      interp::Machine& m = *machines_[worker];
      const float* p[256];
      const size_t n = std::min<size_t>(prog->input_regs.size(), 256);
      for (size_t i = 0; i < n; ++i) p[i] = b.inputs + i * raster::kBatchLanes;
      int lanes = b.num_quads * 4;
      m.run(*prog, p, lanes, &b.live, sptr.data());
      for (int c = 0; c < 4; ++c) {
        float* dst = b.color + size_t(c) * raster::kBatchLanes;
        if (c < cc) std::memcpy(dst, m.output(*prog, size_t(cf + c)), sizeof(float) * size_t(lanes));
        else
          for (int l = 0; l < lanes; ++l) dst[l] = c == 3 ? 1.0f : 0.0f;
      }
      if (depth_out >= 0 && b.depth)
        std::memcpy(b.depth, m.output(*prog, size_t(depth_out)), sizeof(float) * size_t(lanes));
    };
    if (prog->input_regs.size() > 256) {
      *msg = "pixel shader reads more than 256 input scalars";
      return false;
    }
    raster::DrawCall dc;
    dc.state = &state;
    raster::RenderTarget& rt = rts_[target].rt;
    dc.viewport = raster::Viewport{0, 0, rt.width, rt.height, 0.0f, 1.0f};
    dc.topology = topo;
    dc.index_count = count;
    dc.vertices = &sv;
    dc.pixel_shader = &pshader;
    dc.target = &rt;
    dc.depth_stencil = nullptr;
    pipeline_.draw(dc);
  }
  return true;
}

void Runner::test(const Section& s) {
  if (!require_skip_.empty()) {
    add_block(s, BlockStatus::Skipped, require_skip_);
    return;
  }
  if (ps_.present && ps_.expected_fail) {
    add_block(s, BlockStatus::Skipped, "its pixel shader is expected not to compile");
    return;
  }
  if (vs_.present && vs_.expected_fail) {
    add_block(s, BlockStatus::Skipped, "its vertex shader is expected not to compile");
    return;
  }
  if (!ps_.present) {
    add_block(s, BlockStatus::Skipped, "no runnable pixel shader");
    return;
  }
  state_ = raster::RasterState{};
  point_size_[0] = point_size_[1] = 1.0f;
  point_size_[2] = 64.0f;
  point_sprite_ = false;
  for (const Line& l : s.body) {
    std::string msg, skip;
    bool ok = directive(l.text, &msg, &skip);
    if (!skip.empty()) {
      add_block(s, BlockStatus::Skipped, "line " + std::to_string(l.number) + ": " + skip);
      return;
    }
    if (!ok) {
      add_block(s, BlockStatus::Failed, "line " + std::to_string(l.number) + ": " + msg);
      return;
    }
  }
  add_block(s, BlockStatus::Passed, {});
}

ShaderTestResult Runner::run(const std::string& text) {
  result_.path = name_;
  std::vector<Section> sections = split_sections(text);
  for (const Section& s : sections) {
    if (s.kind == "require") {
      require(s);
    } else if (s.kind == "pixel shader") {
      shader(s, ShaderStage::Pixel);
    } else if (s.kind == "vertex shader") {
      shader(s, ShaderStage::Vertex);
    } else if (s.kind == "test") {
      test(s);
    } else if (s.kind == "sampler") {
      parse_sampler(s);
    } else if (s.kind == "srv" || s.kind == "texture") {
      std::string err;
      if (!parse_texture(s, &err)) textures_.erase(s.index);
    } else if (s.kind == "rtv") {
      TextureDesc t;
      std::string err;
      int idx = s.index;
      if (idx >= 0 && idx < 4 && parse_texture(s, &err)) {
        const TextureDesc& d = textures_[s.index];
        rts_[idx].present = true;
        rts_[idx].rt = raster::RenderTarget(d.width, d.height, raster::ColorFormat::A32B32G32R32F);
        const float zero[4] = {0, 0, 0, 0};
        rts_[idx].rt.clear(zero);
      }
      textures_.erase(s.index);
    } else if (s.kind == "input layout") {
      layout_.clear();
      for (const Line& l : s.body) {
        std::vector<std::string> w = split_ws(l.text);
        if (w.size() < 3) continue;
        LayoutElement e;
        e.slot = std::atoi(w[0].c_str());
        bool is_float;
        e.components = format_components(w[1], &is_float);
        std::string sem = w[2];
        if (w.size() > 3) sem += w[3];
        e.semantic = fx::canonical_semantic(sem);
        layout_.push_back(e);
      }
    } else if (s.kind == "vb") {
      std::vector<float> v;
      for (const Line& l : s.body)
        for (const std::string& w : split_ws(l.text)) v.push_back(float(std::strtod(w.c_str(), nullptr)));
      vbs_[s.index] = std::move(v);
    } else if (s.kind == "hull shader" || s.kind == "domain shader" || s.kind == "geometry shader" ||
               s.kind == "compute shader") {
      add_block(s, BlockStatus::Skipped, s.kind + ": a shader model 4+ stage");
    } else if (s.kind == "effect") {
      add_block(s, BlockStatus::Skipped, "[effect] sections are not run");
    }
  }
  return std::move(result_);
}

}  // namespace

ShaderTestResult run_shader_test_text(const std::string& name, const std::string& text,
                                      const ShaderTestOptions& o) {
  raster::set_thread_float_environment();
  Runner r(name, o);
  return r.run(text);
}

ShaderTestResult run_shader_test_file(const std::string& path, const ShaderTestOptions& o) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    ShaderTestResult r;
    r.path = path;
    r.blocks.push_back(ShaderTestBlock{0, "file", BlockStatus::Failed, "cannot read the file", false});
    return r;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return run_shader_test_text(path, ss.str(), o);
}

std::string shader_test_summary(const ShaderTestResult& r) {
  std::string s = r.path + ": " + std::to_string(r.count(BlockStatus::Passed)) + " passed, " +
                  std::to_string(r.count(BlockStatus::Failed)) + " failed, " +
                  std::to_string(r.count(BlockStatus::Skipped)) + " skipped";
  for (const ShaderTestBlock& b : r.blocks)
    if (b.status == BlockStatus::Failed) {
      s += "; first failure [" + b.section + "] at line " + std::to_string(b.line) + ": " + b.message;
      break;
    }
  std::vector<std::string> reasons;
  for (const ShaderTestBlock& b : r.blocks)
    if (b.status == BlockStatus::Skipped && std::find(reasons.begin(), reasons.end(), b.message) == reasons.end())
      reasons.push_back(b.message);
  if (!reasons.empty()) {
    s += "; skipped: ";
    for (size_t i = 0; i < reasons.size(); ++i) s += (i ? "; " : "") + reasons[i];
  }
  return s;
}

}  // namespace fxr::host
