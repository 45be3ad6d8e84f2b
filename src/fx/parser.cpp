// Recursive-descent parser for fx_2_0 effect files (d3d9-reference.md §6.1) and the HLSL
// of shader models 2 and 3 (§5): token helpers, types, declarations and the top level.
// Statements and expressions are in parser_expr.cpp, the effect syntax (annotations,
// techniques, passes, state blocks) in parser_effect.cpp. Codes: parser.h.
#include "fx/parser.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <unordered_map>

#include "fx/parser_impl.h"

namespace fxr::fx {

namespace {

bool parse_scalar_kind(std::string_view s, ScalarKind* k) {
  if (s == "float") *k = ScalarKind::Float;
  else if (s == "half") *k = ScalarKind::Half;
  else if (s == "int") *k = ScalarKind::Int;
  else if (s == "uint" || s == "dword" || s == "DWORD") *k = ScalarKind::Uint;
  else if (s == "bool" || s == "BOOL") *k = ScalarKind::Bool;
  else if (s == "double") *k = ScalarKind::Double;
  else if (s == "min16float" || s == "min10float") *k = ScalarKind::Half;
  else if (s == "min16int" || s == "min12int") *k = ScalarKind::Int;
  else if (s == "min16uint") *k = ScalarKind::Uint;
  else return false;
  return true;
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct ObjectName {
  ObjectKind kind;
  const char* spelling;  // kept in Type::spelling when the kind does not say it all
};

}  // namespace

bool builtin_type(const std::string& name, Type* out) {
  static const std::unordered_map<std::string, ObjectName> objects = {
      {"string", {ObjectKind::String, ""}},
      {"String", {ObjectKind::String, ""}},
      {"texture1D", {ObjectKind::Texture1D, ""}},
      {"Texture1D", {ObjectKind::Texture1D, ""}},
      {"texture2D", {ObjectKind::Texture2D, ""}},
      {"Texture2D", {ObjectKind::Texture2D, ""}},
      {"texture3D", {ObjectKind::Texture3D, ""}},
      {"Texture3D", {ObjectKind::Texture3D, ""}},
      {"textureCUBE", {ObjectKind::TextureCube, ""}},
      {"TextureCube", {ObjectKind::TextureCube, ""}},
      {"textureCube", {ObjectKind::TextureCube, ""}},
      {"Texture1DArray", {ObjectKind::Texture1D, "Texture1DArray"}},
      {"Texture2DArray", {ObjectKind::Texture2D, "Texture2DArray"}},
      {"Texture2DMS", {ObjectKind::Texture2D, "Texture2DMS"}},
      {"Texture2DMSArray", {ObjectKind::Texture2D, "Texture2DMSArray"}},
      {"TextureCubeArray", {ObjectKind::TextureCube, "TextureCubeArray"}},
      {"RWTexture1D", {ObjectKind::Texture1D, "RWTexture1D"}},
      {"RWTexture2D", {ObjectKind::Texture2D, "RWTexture2D"}},
      {"RWTexture3D", {ObjectKind::Texture3D, "RWTexture3D"}},
      {"sampler", {ObjectKind::Sampler, ""}},
      {"sampler1D", {ObjectKind::Sampler1D, ""}},
      {"sampler2D", {ObjectKind::Sampler2D, ""}},
      {"sampler3D", {ObjectKind::Sampler3D, ""}},
      {"samplerCUBE", {ObjectKind::SamplerCube, ""}},
      {"samplerCube", {ObjectKind::SamplerCube, ""}},
      {"SamplerState", {ObjectKind::Sampler, "SamplerState"}},
      {"SamplerComparisonState", {ObjectKind::Sampler, "SamplerComparisonState"}},
      {"GeometryShader", {ObjectKind::GeometryShader, ""}},
      {"HullShader", {ObjectKind::HullShader, ""}},
      {"DomainShader", {ObjectKind::DomainShader, ""}},
      {"ComputeShader", {ObjectKind::ComputeShader, ""}},
      {"BlendState", {ObjectKind::StateObject, "BlendState"}},
      {"DepthStencilState", {ObjectKind::StateObject, "DepthStencilState"}},
      {"RasterizerState", {ObjectKind::StateObject, "RasterizerState"}},
      {"RenderTargetView", {ObjectKind::StateObject, "RenderTargetView"}},
      {"DepthStencilView", {ObjectKind::StateObject, "DepthStencilView"}},
      {"stateblock", {ObjectKind::StateObject, "stateblock"}},
      {"Buffer", {ObjectKind::Buffer, "Buffer"}},
      {"RWBuffer", {ObjectKind::Buffer, "RWBuffer"}},
      {"StructuredBuffer", {ObjectKind::Buffer, "StructuredBuffer"}},
      {"RWStructuredBuffer", {ObjectKind::Buffer, "RWStructuredBuffer"}},
      {"ByteAddressBuffer", {ObjectKind::Buffer, "ByteAddressBuffer"}},
      {"RWByteAddressBuffer", {ObjectKind::Buffer, "RWByteAddressBuffer"}},
  };
  if (auto it = objects.find(name); it != objects.end()) {
    *out = Type::object_of(it->second.kind);
    out->spelling = it->second.spelling;
    return true;
  }
  // texture, vertexshader and pixelshader match in any case (`teXture`, `verteXshadeR`).
  if (name.size() == 7 || name.size() == 11 || name.size() == 12) {
    std::string l = lower(name);
    if (l == "texture") { *out = Type::object_of(ObjectKind::Texture); return true; }
    if (l == "pixelshader") { *out = Type::object_of(ObjectKind::PixelShader); return true; }
    if (l == "vertexshader") { *out = Type::object_of(ObjectKind::VertexShader); return true; }
  }
  if (name == "void") {
    *out = Type::void_type();
    return true;
  }
  if (name == "vector") {
    *out = Type::vector_of(ScalarKind::Float, 4);
    return true;
  }
  if (name == "matrix") {
    *out = Type::matrix_of(ScalarKind::Float, 4, 4);
    return true;
  }
  // scalar, scalarN, scalarNxM
  size_t i = 0;
  while (i < name.size() && !(name[i] >= '0' && name[i] <= '9')) ++i;
  ScalarKind k;
  if (!parse_scalar_kind(std::string_view(name).substr(0, i), &k)) return false;
  if (i == name.size()) {
    *out = Type::scalar_of(k);
    return true;
  }
  std::string_view rest = std::string_view(name).substr(i);
  auto digit = [](char c) { return c >= '1' && c <= '4'; };
  if (rest.size() == 1 && digit(rest[0])) {
    *out = Type::vector_of(k, rest[0] - '0');
    out->vector1 = rest[0] == '1';
    return true;
  }
  if (rest.size() == 3 && digit(rest[0]) && rest[1] == 'x' && digit(rest[2])) {
    *out = Type::matrix_of(k, rest[0] - '0', rest[2] - '0');
    return true;
  }
  return false;
}

namespace detail {

bool is_reserved_word(const std::string& s) {
  static const std::set<std::string> words = {
      "BlendState", "break", "Buffer", "cbuffer", "centroid", "column_major", "compile",
      "CompileShader", "const", "continue", "DepthStencilState", "DepthStencilView", "discard",
      "do", "double", "else", "extern", "false", "for", "fxgroup", "GeometryShader",
      "groupshared", "if", "in", "inline", "inout", "linear", "matrix", "namespace",
      "nointerpolation", "noperspective", "NULL", "out", "packoffset", "pass", "PixelShader",
      "precise", "RasterizerState", "RenderTargetView", "return", "register", "row_major",
      "sampler", "sampler1D", "sampler2D", "sampler3D", "samplerCUBE", "SamplerComparisonState",
      "SamplerState", "sampler_state", "shared", "stateblock", "stateblock_state", "static",
      "string", "struct", "switch", "tbuffer", "technique10", "technique11", "texture",
      "Texture1D", "Texture1DArray", "Texture2D", "Texture2DArray", "Texture2DMS",
      "Texture2DMSArray", "Texture3D", "TextureCube", "TextureCubeArray", "true", "typedef",
      "uniform", "unsigned", "vector", "VertexShader", "void", "volatile", "while", "bool",
      "int", "uint", "half", "float", "dword", "asm", "case", "default"};
  if (words.count(s)) return true;
  return s.size() == 9 && lower(s) == "technique";
}

// ---- token helpers ------------------------------------------------------------------------
void Parser::too_deep(SourceLoc at) {
  if (!too_deep_)
    diags_.error("E2017", at, "nesting is too deep (more than " + std::to_string(kMaxNesting) +
                                  " levels, or an expression more than " + std::to_string(kMaxExprDepth) +
                                  " operations deep); parsing stops here");
  too_deep_ = true;
}

bool Parser::accept(const char* p) {
  if (peek().is_punct(p)) {
    advance();
    return true;
  }
  return false;
}

bool Parser::accept_ident(const char* s) {
  if (peek().is_ident(s)) {
    advance();
    return true;
  }
  return false;
}

bool Parser::expect(const char* p) {
  if (accept(p)) return true;
  error_here("E2001", std::string("expected '") + p + "'" + found());
  return false;
}

std::string Parser::found() const {
  if (at_end()) return " at end of file";
  return " before '" + peek().text + "'";
}

std::string Parser::expect_ident(const char* what) {
  if (peek().kind == TokenKind::Identifier) return advance().text;
  error_here("E2001", std::string("expected ") + what + found());
  return {};
}

std::string Parser::expect_name(const char* what) {
  if (peek().kind == TokenKind::Identifier && is_reserved_word(peek().text)) {
    error_here("E2008", "'" + peek().text + "' is a reserved word and cannot be used as " + what);
    return advance().text;
  }
  return expect_ident(what);
}

// Skips to just after the next ';' at this nesting level, or to a '}' that closes it.
void Parser::recover() {
  int depth = 0;
  while (!at_end()) {
    const Token& t = peek();
    if (t.is_punct("{") || t.is_punct("(") || t.is_punct("[")) ++depth;
    if (t.is_punct("}") || t.is_punct(")") || t.is_punct("]")) {
      if (depth == 0) return;
      --depth;
      if (depth == 0 && t.is_punct("}")) {
        advance();
        accept(";");
        return;
      }
    }
    if (t.is_punct(";") && depth == 0) {
      advance();
      return;
    }
    advance();
  }
}

void Parser::skip_balanced() {
  const std::string open = peek().text;
  const char* close = open == "(" ? ")" : open == "[" ? "]" : open == "{" ? "}" : ">";
  int depth = 0;
  do {
    if (peek().is_punct(open.c_str())) ++depth;
    else if (peek().is_punct(close)) --depth;
    else if (std::string(close) == ">" && peek().is_punct(">>")) depth -= 2;
    advance();
  } while (!at_end() && depth > 0);
}

// ---- types -------------------------------------------------------------------------------
bool Parser::is_type_name(const Token& t) const {
  if (t.kind != TokenKind::Identifier) return false;
  Type ty;
  if (builtin_type(t.text, &ty)) return true;
  if (t.text == "struct" || t.text == "unsigned" || t.text == "InputPatch" || t.text == "OutputPatch") return true;
  return typedefs_.count(t.text) || structs_.count(t.text);
}

// At `struct`: does a body follow (`struct {`, `struct S {`, `struct S : Base {`)?
bool Parser::struct_definition_ahead() const {
  if (peek(1).is_punct("{")) return true;
  if (peek(1).kind != TokenKind::Identifier) return false;
  return peek(2).is_punct("{") ||
         (peek(2).is_punct(":") && peek(3).kind == TokenKind::Identifier && peek(4).is_punct("{"));
}

bool Parser::is_type_start(size_t k) const {
  const Token& t = peek(k);
  if (t.kind != TokenKind::Identifier) return false;
  return is_type_name(t) || is_storage_word(t.text);
}

bool Parser::is_storage_word(const std::string& s) {
  static const std::set<std::string> words = {
      "static", "uniform", "extern", "shared", "const", "volatile", "in", "out", "inout",
      "row_major", "column_major", "nointerpolation", "linear", "centroid", "noperspective",
      "sample", "precise", "inline", "groupshared", "snorm", "unorm", "export"};
  return words.count(s) != 0;
}

uint32_t Parser::storage_flag(const std::string& s) {
  if (s == "static") return kStatic;
  if (s == "uniform") return kUniform;
  if (s == "extern") return kExtern;
  if (s == "shared") return kShared;
  if (s == "const") return kConst;
  if (s == "volatile") return kVolatile;
  if (s == "in") return kIn;
  if (s == "out") return kOut;
  if (s == "inout") return kInOut;
  if (s == "row_major") return kRowMajor;
  if (s == "column_major") return kColumnMajor;
  if (s == "nointerpolation") return kNoInterpolation;
  if (s == "linear") return kLinear;
  if (s == "centroid") return kCentroid;
  return 0;
}

uint32_t Parser::parse_storage() {
  uint32_t flags = 0;
  while (peek().kind == TokenKind::Identifier && is_storage_word(peek().text)) {
    // `sample` and `linear` are modifiers only before a type or another modifier.
    if ((peek().text == "sample" || peek().text == "linear") && !is_type_start(1)) break;
    flags |= storage_flag(advance().text);
  }
  return flags;
}

// vector<float, 3>, matrix<half, 2, 2>: a literal or a folded integer constant.
int Parser::parse_dimension() {
  if (peek().kind == TokenKind::IntLiteral) return int(std::min<uint64_t>(advance().int_value, 1000));
  if (peek().kind == TokenKind::Identifier) {
    auto it = int_constants_.find(peek().text);
    if (it != int_constants_.end()) {
      advance();
      return fold_int(it->second);
    }
  }
  error_here("E2001", "expected an integer" + found());
  return -1;
}

bool Parser::parse_type(Type* out, bool allow_struct_def) {
  const Token& t = peek();
  if (t.kind != TokenKind::Identifier) {
    error_here("E2003", "expected a type" + found());
    return false;
  }
  if (t.text == "struct") {
    if (!allow_struct_def && struct_definition_ahead())
      diag().error("E2013", t.loc, "a struct cannot be defined here");
    StructDecl* s = parse_struct();
    if (!s) return false;
    *out = Type{};
    out->kind = Type::Kind::Struct;
    out->strct = s;
    return true;
  }
  if (t.text == "unsigned") {  // "unsigned int"
    advance();
    if (peek().is_ident("int")) advance();
    *out = Type::scalar_of(ScalarKind::Uint);
    return true;
  }
  if ((t.text == "vector" || t.text == "matrix") && peek(1).is_punct("<")) {
    bool is_vector = t.text == "vector";
    advance();
    advance();
    ScalarKind k = ScalarKind::Float;
    if (!parse_scalar_kind(peek().text, &k)) error_here("E2003", "expected a scalar type" + found());
    else advance();
    int r = 1, c = 4;
    if (expect(",")) {
      r = parse_dimension();
      if (!is_vector && expect(",")) c = parse_dimension();
    }
    if (!accept(">")) {
      error_here("E2001", "expected '>'" + found());
      while (!at_end() && !peek().is_punct(">") && !peek().is_punct(";")) advance();
      accept(">");
    }
    if (is_vector) {
      if (r < 1 || r > 4) diag().error("E2006", t.loc, "vector size must be 1 to 4");
      *out = Type::vector_of(k, r < 1 || r > 4 ? 4 : r);
      out->vector1 = r == 1;
    } else {
      if (r < 1 || r > 4 || c < 1 || c > 4) diag().error("E2006", t.loc, "matrix size must be 1 to 4");
      *out = Type::matrix_of(k, r < 1 || r > 4 ? 4 : r, c < 1 || c > 4 ? 4 : c);
    }
    return true;
  }
  if ((t.text == "InputPatch" || t.text == "OutputPatch") && peek(1).is_punct("<")) {
    // Outside tessellation a patch is an array of its element type (patch-syntax.shader_test).
    SourceLoc at = t.loc;
    std::string kind = t.text;
    advance();
    advance();
    Type element;
    if (!parse_type(&element)) return false;
    int n = expect(",") ? parse_dimension() : 0;
    if (!accept(">")) error_here("E2001", "expected '>'" + found());
    if (n < 1 || element.array_size) {
      diag().error("E2006", at, "a patch needs a non-array element type and a positive size");
      n = 1;
    }
    *out = element;
    out->array_size = n;
    out->spelling = kind;  // the checker makes it const and keeps it out of parameters
    return true;
  }
  if (builtin_type(t.text, out)) {
    advance();
    // Texture2D<float4>, Texture2DMS<float4, 4>, Buffer<uint>: the element type is not kept.
    if (out->kind == Type::Kind::Object && peek().is_punct("<") &&
        (is_type_name(peek(1)) || peek(1).kind == TokenKind::IntLiteral))
      skip_balanced();
    return true;
  }
  if (auto it = typedefs_.find(t.text); it != typedefs_.end()) {
    advance();
    *out = it->second;
    return true;
  }
  if (auto it = structs_.find(t.text); it != structs_.end()) {
    advance();
    *out = Type{};
    out->kind = Type::Kind::Struct;
    out->strct = it->second;
    return true;
  }
  diag().error("E2005", t.loc, "unknown type name '" + t.text + "'");
  advance();
  return false;
}

StructDecl* Parser::parse_struct() {
  Nest nest(*this);
  SourceLoc loc = advance().loc;  // 'struct'
  std::string name;
  if (peek().kind == TokenKind::Identifier) name = expect_name("a struct name");
  // `struct b : a { ... }`: b starts with a's fields (struct-inheritance.shader_test).
  const StructDecl* base = nullptr;
  if (peek().is_punct(":") && peek(1).kind == TokenKind::Identifier && peek(2).is_punct("{")) {
    advance();
    SourceLoc at = peek().loc;
    std::string base_name = advance().text;
    if (auto it = structs_.find(base_name); it != structs_.end()) base = it->second;
    else diag().error("E2005", at, "unknown struct '" + base_name + "'");
  }
  if (!peek().is_punct("{")) {
    if (auto it = structs_.find(name); it != structs_.end()) return it->second;
    diag().error("E2005", loc, "unknown struct '" + name + "'");
    return nullptr;
  }
  auto* s = ast_.make<StructDecl>();
  s->loc = loc;
  s->name = name;
  if (!name.empty()) {
    if (structs_.count(name)) diag().error("E2007", loc, "struct '" + name + "' is already defined");
    structs_[name] = s;
  }
  ast_.structs.push_back(s);
  if (base) s->fields = base->fields;
  expect("{");
  while (!at_end() && !peek().is_punct("}")) {
    size_t before = pos_;
    if (accept(";")) continue;
    uint32_t storage = parse_storage();
    Type ft;
    if (!parse_type(&ft)) {
      recover();
      if (pos_ == before) advance();
      continue;
    }
    storage |= parse_storage();
    do {
      FieldDecl f;
      f.loc = peek().loc;
      f.name = expect_name("a field name");
      f.type = ft;
      f.storage = storage;
      apply_packing(storage, &f.type);
      parse_array_suffix(&f.type);
      while (accept(":")) {
        if (peek().is_ident("packoffset") || peek().is_ident("register")) {
          advance();
          std::string ignored;
          parse_register_args(&ignored);
        } else {
          f.semantic = expect_ident("a semantic");
        }
      }
      if (peek().is_punct("<")) {
        diag().error("E2009", peek().loc, "a struct field cannot have annotations");
        skip_balanced();
      }
      s->fields.push_back(f);
    } while (accept(","));
    if (!expect(";")) recover();
  }
  expect("}");
  return s;
}

void Parser::parse_array_suffix(Type* t, bool* implicit,
                                std::vector<VarDecl::PendingSize>* pending) {
  // `T a[3][4]` is an array of 3 T[4]; a typedef'd array T gets the new dimensions outside
  // its own.
  std::vector<int> dims;
  SourceLoc last;
  while (peek().is_punct("[")) {
    SourceLoc l = last = advance().loc;
    int n = 0;
    if (peek().is_punct("]") && implicit && !*implicit && t->array_size == 0 && dims.empty()) {
      *implicit = true;
      advance();
      dims.push_back(1);  // sized by the checker from the initializer
      continue;
    }
    if (peek().kind == TokenKind::IntLiteral && peek(1).is_punct("]")) {
      n = int(std::min<uint64_t>(advance().int_value, 1u << 30));
    } else if (!peek().is_punct("]")) {
      // A constant expression (e.g. a macro expanding to 2*4, or a static const int).
      Expr* e = parse_expr();
      n = fold_int(e);
      if (n < 0 && pending && e) {
        pending->push_back({int(dims.size()), e, l});
        n = 1;  // until the checker folds it
      }
    } else {
      n = -1;
    }
    expect("]");
    if (n <= 0 || n > 65536) {
      diag().error("E2006", l, "array size must be a positive integer constant (at most 65536)");
      n = 1;
    }
    dims.push_back(n);
  }
  if (dims.empty()) return;
  if (t->array_size) {
    dims.push_back(t->array_size);
    dims.insert(dims.end(), t->inner_dims.begin(), t->inner_dims.end());
  }
  long long total = 1;
  for (int d : dims) total = std::min(total * d, 65537LL);
  if (total > 65536) {
    diag().error("E2006", last, "array is too large (more than 65536 elements)");
    dims.assign(1, 1);
  }
  t->array_size = dims.front();
  t->inner_dims.assign(dims.begin() + 1, dims.end());
}

// Integer constant folding for array sizes: literals, `static const int`s seen so far and
// the operators of C. -1 when not constant (or negative).
int Parser::fold_int(const Expr* e) const {
  if (!e) return -1;
  auto in_range = [](long long v) { return v >= 0 && v <= (1 << 30) ? int(v) : -1; };
  switch (e->kind) {
    case ExprKind::Literal: {
      auto* l = static_cast<const LiteralExpr*>(e);
      if (l->lit_type.kind != Type::Kind::Scalar || l->lit_type.scalar == ScalarKind::Float ||
          l->lit_type.scalar == ScalarKind::Half)
        return -1;
      return in_range((long long)l->value);
    }
    case ExprKind::Ident: {
      auto it = int_constants_.find(static_cast<const IdentExpr*>(e)->name);
      if (it == int_constants_.end() || it->second == e) return -1;
      return fold_int(it->second);
    }
    case ExprKind::Cast: return fold_int(static_cast<const CastExpr*>(e)->operand);
    case ExprKind::Unary: {
      auto* u = static_cast<const UnaryExpr*>(e);
      return u->op == UnaryOp::Plus ? fold_int(u->operand) : -1;
    }
    case ExprKind::Ternary: {
      auto* t = static_cast<const TernaryExpr*>(e);
      int c = fold_int(t->cond);
      if (c < 0) return -1;
      return c ? fold_int(t->then_expr) : fold_int(t->else_expr);
    }
    case ExprKind::Binary: {
      auto* b = static_cast<const BinaryExpr*>(e);
      long long x = fold_int(b->lhs), y = fold_int(b->rhs);
      if (x < 0 || y < 0) return -1;
      switch (b->op) {
        case BinaryOp::Add: return in_range(x + y);
        case BinaryOp::Sub: return in_range(x - y);
        case BinaryOp::Mul: return in_range(x * y);
        case BinaryOp::Div: return y ? in_range(x / y) : -1;
        case BinaryOp::Mod: return y ? in_range(x % y) : -1;
        case BinaryOp::Shl: return y < 31 ? in_range(x << y) : -1;
        case BinaryOp::Shr: return y < 63 ? in_range(x >> y) : -1;
        case BinaryOp::BitAnd: return in_range(x & y);
        case BinaryOp::BitOr: return in_range(x | y);
        case BinaryOp::BitXor: return in_range(x ^ y);
        default: return -1;
      }
    }
    default: return -1;
  }
}

// Matrices without row_major/column_major take the packing of the last
// `#pragma pack_matrix` before them, unless their typedef fixed it.
void Parser::apply_packing(uint32_t storage, Type* t) {
  if (storage & (kRowMajor | kColumnMajor)) {
    bool row = (storage & kRowMajor) != 0;
    if (t->kind == Type::Kind::Matrix && t->packing_fixed && t->row_major != row)
      diag().error("E2018", peek().loc,
                   std::string("a ") + (row ? "row_major" : "column_major") + " modifier on '" +
                       t->str() + "', whose typedef is " + (row ? "column_major" : "row_major"));
    t->row_major = row;
    t->packing_fixed = true;
    return;
  }
  if (t->kind != Type::Kind::Matrix || t->packing_fixed) return;
  for (const PragmaDirective& p : pragmas_) {
    if (p.token_index > pos_) break;
    if (p.name != "pack_matrix") continue;
    for (const Token& a : p.args) {
      if (a.is_ident("row_major")) t->row_major = true;
      if (a.is_ident("column_major")) t->row_major = false;
      if (a.is_ident("row_major") || a.is_ident("column_major")) t->packing_fixed = true;
    }
  }
}

// ---- declarations ------------------------------------------------------------------------
void Parser::run() {
  while (!at_end()) {
    size_t before = pos_;
    top_level();
    if (pos_ == before) advance();  // never loop without progress
  }
}

void Parser::top_level() {
  if (accept(";")) return;
  if (at_technique_keyword()) {
    parse_technique("");
    return;
  }
  if (peek().is_ident("fxgroup")) {
    parse_fxgroup();
    return;
  }
  if (peek().is_ident("typedef")) {
    parse_typedef();
    return;
  }
  // `single cbuffer`: an fx_5_0 modifier, not a keyword, that other targets ignore
  // (cbuffer.shader_test); `single` stays usable as a name, and a type named `single` is
  // no modifier.
  if (peek().is_ident("single") && !typedefs_.count("single") && (peek(1).is_ident("cbuffer") || peek(1).is_ident("tbuffer")))
    advance();
  if (peek().is_ident("cbuffer") || peek().is_ident("tbuffer")) {
    parse_cbuffer();
    return;
  }
  declaration();
}

// cbuffer Name [: register(b0)] [<annotations>] { declarations } — members are globals.
void Parser::parse_cbuffer() {
  advance();
  if (peek().kind == TokenKind::Identifier) expect_name("a cbuffer name");
  while (accept(":")) {
    if (peek().is_ident("register")) {
      advance();
      std::string ignored;
      parse_register_args(&ignored);
    } else {
      expect_ident("a register");
    }
  }
  parse_annotations();
  if (!expect("{")) {
    recover();
    return;
  }
  while (!at_end() && !peek().is_punct("}")) {
    size_t before = pos_;
    if (accept(";")) continue;
    declaration();
    if (pos_ == before) advance();
  }
  expect("}");
  accept(";");
}

void Parser::parse_typedef() {
  advance();
  uint32_t storage = parse_storage();
  Type t;
  if (!parse_type(&t)) {
    recover();
    return;
  }
  storage |= parse_storage();
  apply_packing(storage, &t);
  do {
    SourceLoc at = peek().loc;
    std::string name = expect_name("a type name");
    Type tt = t;
    parse_array_suffix(&tt);
    // An array typedef's matrices keep the packing they have now, column_major without a
    // pragma (majority-pragma.shader_test).
    if (tt.array_size && tt.kind == Type::Kind::Matrix) tt.packing_fixed = true;
    if (!name.empty()) {
      Type existing;
      if (builtin_type(name, &existing))
        diag().error("E2007", at, "'" + name + "' is a built-in type and cannot be redefined");
      else
        typedefs_[name] = tt;
    }
  } while (accept(","));
  if (!expect(";")) recover();
}

// A global variable or a function.
void Parser::declaration() {
  std::vector<std::string> attrs = parse_attributes();
  uint32_t storage = parse_storage();
  const Token& t = peek();
  if (t.is_ident("struct") && struct_definition_ahead()) {
    Type st;
    parse_type(&st);
    if (accept(";")) return;
    storage |= parse_storage();
    global_vars(storage, st);
    return;
  }
  if (!is_type_name(t)) {
    if (t.kind == TokenKind::Identifier && peek(1).kind == TokenKind::Identifier)
      diag().error("E2005", t.loc, "unknown type name '" + t.text + "'");
    else
      diag().error("E2004", t.loc, "expected a declaration" + found());
    recover();
    return;
  }
  Type type;
  if (!parse_type(&type)) {
    recover();
    return;
  }
  storage |= parse_storage();
  if (peek().kind == TokenKind::Identifier && peek(1).is_punct("(")) {
    parse_function(type, storage, attrs);
    return;
  }
  global_vars(storage, type);
}

std::vector<std::string> Parser::parse_attributes() {
  std::vector<std::string> out;
  while (peek().is_punct("[") && peek(1).kind == TokenKind::Identifier &&
         (peek(2).is_punct("]") || peek(2).is_punct("("))) {
    advance();
    out.push_back(advance().text);
    if (peek().is_punct("(")) skip_balanced();
    expect("]");
  }
  return out;
}

void Parser::global_vars(uint32_t storage, const Type& base) {
  do {
    VarDecl* v = parse_var_tail(storage, base, true);
    if (!v) {
      recover();
      return;
    }
    v->is_global = true;
    ast_.globals.push_back(v);
  } while (accept(","));
  if (!expect(";")) recover();
}

// register(c4), register(ps, s0), packoffset(c0.x): the tokens between the parentheses.
void Parser::parse_register_args(std::string* out) {
  if (!expect("(")) return;
  int depth = 1;
  while (!at_end()) {
    if (peek().is_punct("(")) ++depth;
    if (peek().is_punct(")") && --depth == 0) break;
    if (peek().is_punct(";") || peek().is_punct("{")) break;
    *out += advance().text;
  }
  expect(")");
}

// name [array] [: semantic] [: register(x)] [<annotations>] [= init | sampler_state {...} | {...}]
VarDecl* Parser::parse_var_tail(uint32_t storage, const Type& base, bool global) {
  auto* v = ast_.make<VarDecl>();
  v->loc = peek().loc;
  v->name = expect_name("a variable name");
  if (v->name.empty()) return nullptr;
  v->type = base;
  v->storage = storage;
  apply_packing(storage, &v->type);
  parse_array_suffix(&v->type, &v->implicit_size, &v->pending_sizes);
  while (accept(":")) {
    if (peek().is_ident("register")) {
      advance();
      parse_register_args(&v->register_binding);
    } else if (peek().is_ident("packoffset")) {
      advance();
      std::string ignored;
      parse_register_args(&ignored);
    } else {
      v->semantic = expect_ident("a semantic");
    }
  }
  SourceLoc ann_loc = peek().loc;
  v->annotations = parse_annotations();
  if (!global && !v->annotations.empty()) {
    diag().error("E2009", ann_loc, "a local variable cannot have annotations");
    v->annotations.clear();
  }
  auto state_block_here = [&](SourceLoc at) {
    if (!global) diag().error("E2011", at, "a state block is not allowed inside a function");
    v->has_state_block = true;
  };
  if (accept("=")) {
    if (peek().is_ident("sampler_state") || peek().is_ident("stateblock_state")) {
      state_block_here(peek().loc);
      InitListExpr* ss = parse_sampler_state_value();
      v->init = ss;
      v->sampler_states = ss->sampler_states;
    } else if (peek().is_ident("asm")) {
      skip_asm_block(advance().loc);
    } else {
      v->init = parse_initializer();
      if (!v->init) return nullptr;
    }
  } else if (peek().is_punct("{")) {
    // `SamplerState s { ... };`, `Texture2D t { ... };` and, as fxc accepts on a
    // declarator of any type (state-block-syntax.shader_test), `float f { ... }`, also in
    // a function, or a list of blocks, one per component: `float2 v { {...}, {...} }`.
    if (v->type.kind == Type::Kind::Object) state_block_here(peek().loc);
    v->has_state_block = v->type.kind == Type::Kind::Object;
    v->sampler_states = parse_state_blocks(v->type);
  }
  if ((storage & kConst) && v->init && v->type.kind == Type::Kind::Scalar &&
      (v->type.scalar == ScalarKind::Int || v->type.scalar == ScalarKind::Uint) &&
      ((storage & kStatic) || !global))
    int_constants_[v->name] = v->init;
  return v;
}

void Parser::parse_function(const Type& ret, uint32_t storage, std::vector<std::string> attrs) {
  (void)storage;
  auto* f = ast_.make<FunctionDecl>();
  f->loc = peek().loc;
  f->name = expect_name("a function name");
  f->return_type = ret;
  f->attributes = std::move(attrs);
  expect("(");
  if (peek().is_ident("void") && peek(1).is_punct(")")) advance();
  while (!at_end() && !peek().is_punct(")")) {
    size_t before = pos_;
    uint32_t ps = parse_storage();
    // Geometry-shader primitive prefixes.
    while (peek().is_ident("point") || peek().is_ident("line") || peek().is_ident("triangle") ||
           peek().is_ident("lineadj") || peek().is_ident("triangleadj"))
      advance();
    ps |= parse_storage();
    Type pt;
    if (!parse_type(&pt)) {
      while (!at_end() && !peek().is_punct(",") && !peek().is_punct(")") && !peek().is_punct("{")) advance();
      if (pos_ == before) advance();
      if (!accept(",")) break;
      continue;
    }
    ps |= parse_storage();
    auto* p = ast_.make<VarDecl>();
    p->loc = peek().loc;
    p->name = expect_name("a parameter name");
    p->type = pt;
    p->storage = ps;
    p->is_param = true;
    apply_packing(ps, &p->type);
    parse_array_suffix(&p->type);
    while (accept(":")) {
      if (peek().is_ident("register") || peek().is_ident("packoffset")) {
        advance();
        parse_register_args(&p->register_binding);
      } else {
        p->semantic = expect_ident("a semantic");
      }
    }
    if (accept("=")) p->default_arg = parse_initializer();
    f->params.push_back(p);
    if (!accept(",")) break;
  }
  expect(")");
  while (accept(":")) {
    if (peek().is_ident("register")) {
      advance();
      std::string ignored;
      parse_register_args(&ignored);
    } else {
      f->return_semantic = expect_ident("a semantic");
    }
  }
  if (accept(";")) {
    ast_.functions.push_back(f);
    return;
  }
  if (!peek().is_punct("{")) {
    error_here("E2001", "expected '{' or ';' after the parameters of '" + f->name + "'" + found());
    recover();
    ast_.functions.push_back(f);
    return;
  }
  ++function_depth_;
  f->body = parse_block();
  --function_depth_;
  ast_.functions.push_back(f);
}

}  // namespace detail

void parse(const TokenList& tokens, const std::vector<PragmaDirective>& pragmas, Ast& ast,
           Diagnostics& diags) {
  if (tokens.empty()) return;
  detail::Parser p(tokens, ast, diags, pragmas);
  p.run();
}

void parse(const TokenList& tokens, Ast& ast, Diagnostics& diags) {
  static const std::vector<PragmaDirective> none;
  parse(tokens, none, ast, diags);
}

}  // namespace fxr::fx
