// The grammar of fx_2_0 effects and SM2/3 HLSL (d3d9-reference.md §5–§6), one test per rule:
// the syntax tree it builds, and the E2xxx diagnostic (code and line:col) when it is broken.
#include "frontend_support.h"

namespace fxr::fx {
namespace {

using test::parse_only;
using test::Parsed;

const VarDecl* global(const Ast& a, const std::string& name) {
  for (const VarDecl* v : a.globals)
    if (v->name == name) return v;
  return nullptr;
}
const FunctionDecl* function(const Ast& a, const std::string& name) {
  for (const FunctionDecl* f : a.functions)
    if (f->name == name) return f;
  return nullptr;
}

// ---- top-level declarations ---------------------------------------------------------------
TEST(FrontendParser, StorageClassesOfParameters) {
  auto p = parse_only(
      "static float a; uniform float b; extern float c; shared float d; const float e = 1;\n"
      "volatile float f; static const int g = 2; row_major float4x4 h; column_major float3x3 i;\n");
  ASSERT_EQ(p->codes(), "");
  EXPECT_EQ(global(p->ast, "a")->storage, uint32_t(kStatic));
  EXPECT_EQ(global(p->ast, "b")->storage, uint32_t(kUniform));
  EXPECT_EQ(global(p->ast, "c")->storage, uint32_t(kExtern));
  EXPECT_EQ(global(p->ast, "d")->storage, uint32_t(kShared));
  EXPECT_EQ(global(p->ast, "e")->storage, uint32_t(kConst));
  EXPECT_EQ(global(p->ast, "f")->storage, uint32_t(kVolatile));
  EXPECT_EQ(global(p->ast, "g")->storage, uint32_t(kStatic | kConst));
  EXPECT_TRUE(global(p->ast, "h")->type.row_major);
  EXPECT_FALSE(global(p->ast, "i")->type.row_major);
  EXPECT_TRUE(global(p->ast, "a")->is_global);
}

TEST(FrontendParser, SemanticsRegistersAndPackoffset) {
  auto p = parse_only("float4x4 WVP : WorldViewProjection : register(c4);\nfloat4 k : packoffset(c0.x);\n");
  ASSERT_EQ(p->codes(), "");
  EXPECT_EQ(global(p->ast, "WVP")->semantic, "WorldViewProjection");
  EXPECT_EQ(global(p->ast, "WVP")->register_binding, "c4");
  EXPECT_EQ(global(p->ast, "k")->semantic, "");
}

TEST(FrontendParser, SeveralDeclaratorsAndArrays) {
  auto p = parse_only("float a = 1, b[3], c[2][2];\nstatic const int N = 2 * 3;\nfloat d[N + 1];\nfloat e[] = {1, 2};\n");
  ASSERT_EQ(p->codes(), "");
  EXPECT_EQ(global(p->ast, "b")->type.array_size, 3);
  EXPECT_EQ(global(p->ast, "c")->type.array_size, 2);  // an array of float[2]
  EXPECT_EQ(global(p->ast, "c")->type.inner_dims, std::vector<int>{2});
  EXPECT_EQ(global(p->ast, "c")->type.element().array_size, 2);
  EXPECT_EQ(global(p->ast, "c")->type.total_components(), 4);
  EXPECT_EQ(global(p->ast, "d")->type.array_size, 7);  // a folded static const
  EXPECT_TRUE(global(p->ast, "e")->implicit_size);
}

TEST(FrontendParser, BadArraySizes) {
  // A literal size is checked by the parser; an expression it cannot fold waits for the
  // checker, which folds in scope and truncates a float (fxc at shader model 2-5).
  auto p = parse_only(
      "float a[0];\nfloat b[x];\nfloat c[1.5];\nstatic const float k = 2.5;\nfloat d[k * 2];\n");
  EXPECT_EQ(p->codes(), "E2006@1:8");
  EXPECT_EQ(global(p->ast, "b")->pending_sizes.size(), 1u);
  auto checked = parse_only(
      "float b[x];\nfloat c[1.5];\nstatic const float k = 2.5;\nfloat d[k * 2];\nfloat e[k - 3];\n",
      true);
  const std::string codes = " " + checked->codes() + " ";
  EXPECT_EQ(codes.find("E2006@1:8"), std::string::npos) << codes;  // the unknown name is the error
  EXPECT_EQ(codes.find("E2006@2:8"), std::string::npos) << codes;
  EXPECT_NE(codes.find(" E2006@5:8 "), std::string::npos) << codes;  // -0.5 truncates to 0
  EXPECT_EQ(global(checked->ast, "c")->type.array_size, 1);
  EXPECT_EQ(global(checked->ast, "d")->type.array_size, 5);
}

TEST(FrontendParser, AnnotationsOfEveryType) {
  auto p = parse_only(
      "float4 c : DIFFUSE < string UIName = \"Colour\" \" (rgb)\"; float UIMin = -1.0; int n = 3, m = 4;\n"
      "  bool b = true; float2 r = {1, 2}; float a[] = {1, 2, 3}; row_major float2x2 q = {1, 2, 3, 4}; > = {1, 1, 1, 1};\n");
  ASSERT_EQ(p->codes(), "");
  const auto& a = global(p->ast, "c")->annotations;
  ASSERT_EQ(a.size(), 8u);
  EXPECT_EQ(a[0].name, "UIName");
  EXPECT_EQ(static_cast<const LiteralExpr*>(a[0].value)->text, "Colour (rgb)");  // strings concatenate
  EXPECT_EQ(a[2].name, "n");
  EXPECT_EQ(a[3].name, "m");
  EXPECT_EQ(a[4].type.scalar, ScalarKind::Bool);
  EXPECT_EQ(a[5].type.cols, 2);
  EXPECT_TRUE(a[6].implicit_size);
  EXPECT_TRUE(a[7].type.row_major);
}

TEST(FrontendParser, AnnotationErrors) {
  EXPECT_EQ(parse_only("technique < int a = 1 > {}")->codes(), "E2001@1:23");  // missing ';'
  EXPECT_EQ(parse_only("technique < int a; > {}")->codes(), "E2010@1:17");
  EXPECT_EQ(parse_only("technique < int a = 0; float a = 1; > {}")->codes(), "E2007@1:30");
  EXPECT_EQ(parse_only("technique < static int a = 5; > {}")->codes(), "E2012@1:13");
  EXPECT_EQ(parse_only("technique < struct s { int a; } v = {2}; > {}")->codes(), "E2013@1:13");
  EXPECT_EQ(parse_only("void f() { float v < int a = 1; > = 0; }")->codes(), "E2009@1:20");
  // An empty list on a local is accepted (vkd3d effect-annotations-fx_2 L0058).
  EXPECT_EQ(parse_only("void f() { float v < > = 0; }")->codes(), "");
}

TEST(FrontendParser, InitializersNestedAndConstructed) {
  auto p = parse_only("float4 a = {1, {{{2, {3}}, 4}}};\nfloat4 b = {1, float2(2, 3), 4};\nfloat4x4 m = {1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1};\nfloat s = 2;\n");
  ASSERT_EQ(p->codes(), "");
  EXPECT_EQ(global(p->ast, "a")->init->kind, ExprKind::InitList);
  auto* b = static_cast<const InitListExpr*>(global(p->ast, "b")->init);
  EXPECT_EQ(b->items[1]->kind, ExprKind::Construct);
  EXPECT_EQ(static_cast<const InitListExpr*>(global(p->ast, "m")->init)->items.size(), 16u);
}

TEST(FrontendParser, TextureTypes) {
  auto p = parse_only(
      "texture t0; Texture t1; teXture t2; texture1D t3; texture2D t4; texture3D t5; textureCUBE t6;\n"
      "Texture2D<float4> t7; Texture2DMS<float4, 4> t8; Texture2DArray Texture : register(t0);\n");
  ASSERT_EQ(p->codes(), "");
  EXPECT_EQ(global(p->ast, "t2")->type.object, ObjectKind::Texture);
  EXPECT_EQ(global(p->ast, "t6")->type.object, ObjectKind::TextureCube);
  EXPECT_EQ(global(p->ast, "t8")->type.str(), "Texture2DMS");
  EXPECT_EQ(global(p->ast, "Texture")->type.object, ObjectKind::Texture2D);  // a type name as a variable
}

TEST(FrontendParser, SamplerTypesAndStateBlocks) {
  auto p = parse_only(
      "texture T;\nsampler2D s = sampler_state { Texture = <T>; MinFilter = LINEAR; AddressU[0] = WRAP; };\n"
      "samplerCUBE c = sampler_state { Texture = (T); };\nSamplerState d { Filter = MIN_MAG_MIP_LINEAR; };\n"
      "sampler a[2] = { sampler_state { MipFilter = POINT; }, sampler_state { MipFilter = LINEAR; } };\n"
      "sampler1D s1; sampler3D s3; sampler g;\n");
  ASSERT_EQ(p->codes(), "");
  const VarDecl* s = global(p->ast, "s");
  ASSERT_EQ(s->sampler_states.size(), 3u);
  EXPECT_TRUE(s->sampler_states[0]->is_reference);
  EXPECT_EQ(s->sampler_states[2]->index, 0);
  EXPECT_EQ(global(p->ast, "c")->sampler_states[0]->value->kind, ExprKind::Ident);
  EXPECT_TRUE(global(p->ast, "d")->has_state_block);
  auto* list = static_cast<const InitListExpr*>(global(p->ast, "a")->init);
  ASSERT_EQ(list->items.size(), 2u);
  EXPECT_TRUE(static_cast<const InitListExpr*>(list->items[1])->is_sampler_state);
}

TEST(FrontendParser, StateBlockErrors) {
  EXPECT_EQ(parse_only("sampler s = sampler_state;")->codes(), "E2001@1:26");
  EXPECT_EQ(parse_only("sampler s {} = sampler_state {};")->codes(), "E2001@1:14");
  EXPECT_EQ(parse_only("sampler s = 1 + sampler_state {};")->codes(), "E2011@1:17");
  EXPECT_EQ(parse_only("sampler_state {};")->codes(), "E2004@1:1");
  EXPECT_EQ(parse_only("void f() { sampler s = sampler_state { MipFilter = POINT; }; }")->codes(), "E2011@1:24");
  EXPECT_EQ(parse_only("sampler s = sampler_state { foo = float; };")->codes(), "E2002@1:35");
  EXPECT_EQ(parse_only("technique { pass { dogs[1][1] = 1; } }")->codes(), "E2015@1:27");
  EXPECT_EQ(parse_only("technique { pass { cat = SetPixelShader(x); } }")->codes(), "E2016@1:26");
}

TEST(FrontendParser, StructsAndTypedefs) {
  auto p = parse_only(
      "struct V { float4 p : POSITION; float2 uv[2] : TEXCOORD0; row_major float3x3 m; };\n"
      "typedef float3 color; typedef V VIn, VIn2[2]; struct { int a; } anon;\n"
      "color c; VIn2 arr; vector<float, 3> v3; matrix<half, 2, 3> m23; vector vv; matrix mm;\n");
  ASSERT_EQ(p->codes(), "");
  ASSERT_EQ(p->ast.structs.size(), 2u);
  const StructDecl* v = p->ast.structs[0];
  EXPECT_EQ(v->fields[1].semantic, "TEXCOORD0");
  EXPECT_EQ(v->fields[1].type.array_size, 2);
  EXPECT_TRUE(v->fields[2].type.row_major);
  EXPECT_EQ(global(p->ast, "c")->type.cols, 3);
  EXPECT_EQ(global(p->ast, "arr")->type.array_size, 2);
  EXPECT_EQ(global(p->ast, "arr")->type.strct, v);
  EXPECT_EQ(global(p->ast, "v3")->type.str(), "float3");
  EXPECT_EQ(global(p->ast, "m23")->type.str(), "half2x3");
  EXPECT_EQ(global(p->ast, "vv")->type.str(), "float4");
  EXPECT_EQ(global(p->ast, "mm")->type.str(), "float4x4");
  EXPECT_EQ(global(p->ast, "anon")->type.kind, Type::Kind::Struct);
}

TEST(FrontendParser, TypeErrors) {
  EXPECT_EQ(parse_only("Foo x;")->codes(), "E2005@1:1");
  EXPECT_EQ(parse_only("vector<float, 5> v;")->codes(), "E2006@1:1");
  EXPECT_EQ(parse_only("struct S { int a; }; struct S { int b; };")->codes(), "E2007@1:22");
  EXPECT_EQ(parse_only("typedef float4 float3;")->codes(), "E2007@1:16");
  EXPECT_EQ(parse_only("+;")->codes(), "E2004@1:1");
}

TEST(FrontendParser, PackMatrixPragma) {
  auto p = parse_only("float4x4 a;\n#pragma pack_matrix(row_major)\nfloat4x4 b; column_major float4x4 c;\n"
                      "#pragma pack_matrix(column_major)\nfloat4x4 d;\n");
  ASSERT_EQ(p->codes(), "");
  EXPECT_FALSE(global(p->ast, "a")->type.row_major);
  EXPECT_TRUE(global(p->ast, "b")->type.row_major);
  EXPECT_FALSE(global(p->ast, "c")->type.row_major);
  EXPECT_FALSE(global(p->ast, "d")->type.row_major);
}

TEST(FrontendParser, ReservedWordsCannotBeNames) {
  EXPECT_EQ(parse_only("float teChnique;")->codes(), "E2008@1:7");
  EXPECT_EQ(parse_only("float technique10;")->codes(), "E2008@1:7");
  EXPECT_EQ(parse_only("void f() { float4 fxgroup = 0; }")->codes(), "E2008@1:19");
  EXPECT_EQ(parse_only("float pass(float x) { return x; }")->codes(), "E2008@1:7");
  EXPECT_EQ(parse_only("void f(float return) {}")->codes(), "E2008@1:14");
  // Only `technique` ignores case; technique10 and fxgroup are case-sensitive words.
  EXPECT_EQ(parse_only("typedef float4 Technique10; float fxGroup;")->codes(), "");
}

// ---- cbuffers -------------------------------------------------------------------------------
TEST(FrontendParser, CbufferMembersAreGlobals) {
  auto p = parse_only("cbuffer cb : register(b1) < int i = 1; > { float4 m1; float m2 : packoffset(c1); };\n"
                      "cbuffer cb < int i = 2; > { float4 m3; }\n");
  ASSERT_EQ(p->codes(), "");
  EXPECT_TRUE(global(p->ast, "m1") && global(p->ast, "m2") && global(p->ast, "m3"));
}

// ---- functions ------------------------------------------------------------------------------
TEST(FrontendParser, FunctionsParametersSemanticsDefaults) {
  auto p = parse_only(
      "float4 proto(float4 x);\n"
      "[maxvertexcount(3)] float4 F(in float4 p : POSITION, out float2 uv : TEXCOORD0, inout float3 n,\n"
      "  uniform float k = 2, float w[2] : BLENDWEIGHT) : COLOR0 { uv = p.xy; return p * k; }\n"
      "void G(void) {}\n");
  ASSERT_EQ(p->codes(), "");
  const FunctionDecl* f = function(p->ast, "F");
  ASSERT_TRUE(f);
  ASSERT_EQ(f->params.size(), 5u);
  EXPECT_EQ(f->params[0]->storage, uint32_t(kIn));
  EXPECT_EQ(f->params[0]->semantic, "POSITION");
  EXPECT_EQ(f->params[1]->storage, uint32_t(kOut));
  EXPECT_EQ(f->params[2]->storage, uint32_t(kInOut));
  EXPECT_EQ(f->params[3]->storage, uint32_t(kUniform));
  ASSERT_TRUE(f->params[3]->default_arg);
  EXPECT_EQ(f->params[4]->type.array_size, 2);
  EXPECT_EQ(f->return_semantic, "COLOR0");
  EXPECT_EQ(f->attributes, std::vector<std::string>{"maxvertexcount"});
  EXPECT_FALSE(function(p->ast, "proto")->body);
  EXPECT_TRUE(function(p->ast, "G")->params.empty());
}

TEST(FrontendParser, FunctionErrors) {
  EXPECT_EQ(parse_only("float f(float x) return x;")->codes(), "E2001@1:18");
  EXPECT_EQ(parse_only("float f(float x { return x; }")->codes(), "E2001@1:17");  // the body still parses
}

// ---- statements -----------------------------------------------------------------------------
const BlockStmt* body_of(const Parsed& p, const char* name = "f") { return function(p.ast, name)->body; }

TEST(FrontendParser, EveryStatement) {
  auto p = parse_only(
      "void f(float x) {\n"
      "  float a = 0, b[2]; const int k = 2; struct L { float q; } l;\n"
      "  if (x > 0) a = 1; else if (x < 0) a = 2; else { a = 3; }\n"
      "  [unroll(4)] for (int i = 0; i < 4; i++) { if (i == 2) continue; a += i; }\n"
      "  [loop] while (a > 1) { a -= 1; break; }\n"
      "  do { a *= 2; } while (a < 10);\n"
      "  [branch] switch (k) { case 1: a = 1; break; case 2: default: a = 2; }\n"
      "  [flatten] if (a) discard;\n"
      "  ;\n"
      "  return;\n"
      "}\n");
  ASSERT_EQ(p->codes(), "");
  const auto& s = body_of(*p)->stmts;
  ASSERT_EQ(s.size(), 11u);
  EXPECT_EQ(s[0]->kind, StmtKind::Decl);
  EXPECT_EQ(static_cast<const DeclStmt*>(s[0])->vars.size(), 2u);
  EXPECT_EQ(s[1]->kind, StmtKind::Decl);
  EXPECT_EQ(s[2]->kind, StmtKind::Decl);
  EXPECT_EQ(s[3]->kind, StmtKind::If);
  EXPECT_EQ(static_cast<const IfStmt*>(s[3])->else_stmt->kind, StmtKind::If);
  EXPECT_EQ(s[4]->kind, StmtKind::For);
  EXPECT_EQ(s[4]->attributes, std::vector<std::string>{"unroll"});
  EXPECT_EQ(s[5]->kind, StmtKind::While);
  EXPECT_EQ(s[5]->attributes, std::vector<std::string>{"loop"});
  EXPECT_EQ(s[6]->kind, StmtKind::DoWhile);
  ASSERT_EQ(s[7]->kind, StmtKind::Switch);
  EXPECT_EQ(static_cast<const SwitchStmt*>(s[7])->cases.size(), 3u);
  EXPECT_EQ(static_cast<const SwitchStmt*>(s[7])->cases[2].value, nullptr);
  EXPECT_EQ(s[8]->attributes, std::vector<std::string>{"flatten"});
  EXPECT_EQ(static_cast<const IfStmt*>(s[8])->then_stmt->kind, StmtKind::Discard);
  EXPECT_EQ(s[9]->kind, StmtKind::Empty);
  EXPECT_EQ(s[10]->kind, StmtKind::Return);
}

TEST(FrontendParser, StatementErrorsRecoverAndContinue) {
  auto p = parse_only("void f() {\n  float a = ;\n  if (a) { a = 1 }\n  while a) {}\n  else a = 2;\n}\n");
  EXPECT_EQ(p->codes(), "E2002@2:13 E2001@3:18 E2001@4:9 E2001@5:3");
}

// ---- expressions ----------------------------------------------------------------------------
const Expr* init_of(const Parsed& p, const std::string& name) { return global(p.ast, name)->init; }

TEST(FrontendParser, PrecedenceAndAssociativity) {
  auto p = parse_only("static float a = 1 + 2 * 3 - 4;\nstatic bool b = 1 < 2 && 3 > 2 || 0;\nstatic int c = 1 << 2 + 1;\n"
                      "static float d = true ? 1 : false ? 2 : 3;\n");
  ASSERT_EQ(p->codes(), "");
  auto* a = static_cast<const BinaryExpr*>(init_of(*p, "a"));
  EXPECT_EQ(a->op, BinaryOp::Sub);  // (1 + 2*3) - 4
  EXPECT_EQ(static_cast<const BinaryExpr*>(a->lhs)->op, BinaryOp::Add);
  EXPECT_EQ(static_cast<const BinaryExpr*>(init_of(*p, "b"))->op, BinaryOp::LogicalOr);
  EXPECT_EQ(static_cast<const BinaryExpr*>(init_of(*p, "c"))->op, BinaryOp::Shl);
  auto* d = static_cast<const TernaryExpr*>(init_of(*p, "d"));
  EXPECT_EQ(d->else_expr->kind, ExprKind::Ternary);  // right-associative
}

TEST(FrontendParser, PostfixUnaryCastsAndConstructors) {
  auto p = parse_only(
      "Texture2D T; SamplerState S; float4 v; float4x4 m;\n"
      "void f() { float x = -v.x + !v.y; float3 c = (float3)v; float4 k = float4(v.xy, 1, 2);\n"
      "  float e = m._m00 + m[1][2] + m[3].x; float4 s = T.Sample(S, v.xy); x++; --x; x += 1; x = (x, 2);\n"
      "  vector<float, 2> w = vector<float, 2>(1, 2); uint u = (unsigned int)x; }\n");
  ASSERT_EQ(p->codes(), "");
  const auto& s = body_of(*p)->stmts;
  auto init = [&](size_t i) { return static_cast<const DeclStmt*>(s[i])->vars[0]->init; };
  EXPECT_EQ(static_cast<const BinaryExpr*>(init(0))->lhs->kind, ExprKind::Unary);
  EXPECT_EQ(init(1)->kind, ExprKind::Cast);
  EXPECT_EQ(init(2)->kind, ExprKind::Construct);
  auto* sample = static_cast<const CallExpr*>(init(4));
  EXPECT_TRUE(sample->is_method);
  EXPECT_EQ(sample->name, "Sample");
  ASSERT_EQ(sample->args.size(), 3u);  // the object, then the arguments
  EXPECT_EQ(static_cast<const ExprStmt*>(s[5])->expr->kind, ExprKind::Unary);
  auto* compound = static_cast<const AssignExpr*>(static_cast<const ExprStmt*>(s[7])->expr);
  EXPECT_TRUE(compound->compound);
  EXPECT_EQ(init(10)->kind, ExprKind::Cast);
}

TEST(FrontendParser, Literals) {
  auto p = parse_only("static int a = 0x1F; static uint b = 7u; static float c = 1.5f; static half d = 2.0h;\n"
                      "static float e = .5e1; static bool t = TRUE; string s = \"x\" \"y\";\n");
  ASSERT_EQ(p->codes(), "");
  auto lit = [&](const char* n) { return static_cast<const LiteralExpr*>(init_of(*p, n)); };
  EXPECT_EQ(lit("a")->value, 31);
  EXPECT_EQ(lit("b")->lit_type.scalar, ScalarKind::Uint);
  EXPECT_EQ(lit("c")->lit_type.scalar, ScalarKind::Float);
  EXPECT_EQ(lit("d")->lit_type.scalar, ScalarKind::Half);
  EXPECT_EQ(lit("e")->value, 5.0);
  EXPECT_EQ(lit("t")->lit_type.scalar, ScalarKind::Bool);
  EXPECT_EQ(lit("s")->text, "xy");
}

TEST(FrontendParser, ExpressionErrors) {
  EXPECT_EQ(parse_only("static float a = (1 + ;")->codes(), "E2002@1:23");
  EXPECT_EQ(parse_only("static float a = float;")->codes(), "E2002@1:18");
  EXPECT_EQ(parse_only("static float a = 1 ? 2;")->codes(), "E2001@1:23");
  EXPECT_EQ(parse_only("void f() { v. = 1; }")->codes(), "E2001@1:15");
}

// ---- techniques -------------------------------------------------------------------------------
TEST(FrontendParser, TechniquesPassesAndStates) {
  auto p = parse_only(
      "float4 VS() : POSITION { return 0; } float4 PS() : COLOR { return 1; } texture T; vertexshader vsh;\n"
      "technique Main < string Script = \"Pass=p0;\"; > {\n"
      "  pass p0 < float Weight = 0.5; > {\n"
      "    ZEnable = true; CullMode = NONE; ColorWriteEnable = RED | GREEN; Texture[1] = <T>; Texture[2] = (T);\n"
      "    VertexShader = compile vs_2_0 VS(); PixelShader = CompileShader(ps_2_0, PS()); FogColor = float4(1, 0, 0, 1);\n"
      "  }\n"
      "  pass { VertexShader = (vsh); PixelShader = NULL; }\n"
      "}\n"
      "TECHNIQUE second {} Technique third { pass {} }\n"
      "technique10 d10 { pass { SetVertexShader(CompileShader(vs_4_0, VS())); SetPixelShader(NULL); } }\n"
      "technique11 d11 {}\n");
  ASSERT_EQ(p->codes(), "");
  ASSERT_EQ(p->ast.techniques.size(), 5u);
  const TechniqueDecl* t = p->ast.techniques[0];
  EXPECT_EQ(t->name, "Main");
  EXPECT_EQ(t->keyword, "technique");
  ASSERT_EQ(t->annotations.size(), 1u);
  ASSERT_EQ(t->passes.size(), 2u);
  const PassDecl* p0 = t->passes[0];
  EXPECT_EQ(p0->name, "p0");
  EXPECT_EQ(p0->annotations[0].name, "Weight");
  ASSERT_EQ(p0->states.size(), 8u);
  EXPECT_EQ(p0->states[2]->value->kind, ExprKind::Binary);
  EXPECT_EQ(p0->states[3]->index, 1);
  EXPECT_TRUE(p0->states[3]->is_reference);
  EXPECT_EQ(p0->states[5]->value->kind, ExprKind::Compile);
  auto* cs = static_cast<const CompileExpr*>(p0->states[6]->value);
  EXPECT_EQ(cs->profile, "ps_2_0");
  EXPECT_EQ(cs->call->name, "PS");
  EXPECT_EQ(t->passes[1]->name, "");
  EXPECT_EQ(p->ast.techniques[1]->keyword, "technique");  // TECHNIQUE
  EXPECT_EQ(p->ast.techniques[3]->keyword, "technique10");
  EXPECT_TRUE(p->ast.techniques[3]->is_technique10);
  const StateAssignment* call = p->ast.techniques[3]->passes[0]->states[0];
  EXPECT_TRUE(call->is_call);
  EXPECT_EQ(call->name, "SetVertexShader");
  ASSERT_EQ(call->call_args.size(), 1u);
  EXPECT_EQ(call->call_args[0]->kind, ExprKind::Compile);
  EXPECT_EQ(p->ast.techniques[4]->keyword, "technique11");
}

TEST(FrontendParser, StateValuesOfEveryForm) {
  auto p = parse_only(
      "technique { pass {\n"
      "  cat = {1, 2, {3, \"string\"}}; dogs[3] = {1, {2, {4}}, 3, any_identifier};\n"
      "  SrcBlend = SrcAlpha; FogDensity = 0.5 * 2; Sampler[0] = sampler_state { MinFilter = POINT; };\n"
      "  SetBlendState(NoBlend, float4(0, 0, 0, 0), 0xFFFFFFFF);\n"
      "} }\n");
  ASSERT_EQ(p->codes(), "");
  const auto& s = p->ast.techniques[0]->passes[0]->states;
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0]->value->kind, ExprKind::InitList);
  EXPECT_EQ(s[1]->index, 3);
  EXPECT_EQ(s[2]->value->kind, ExprKind::Ident);
  EXPECT_EQ(s[3]->value->kind, ExprKind::Binary);
  EXPECT_TRUE(static_cast<const InitListExpr*>(s[4]->value)->is_sampler_state);
  EXPECT_EQ(s[5]->call_args.size(), 3u);
}

TEST(FrontendParser, AsmBlocksAreNotImplemented) {
  auto p = parse_only("technique { pass { VertexShader = asm { vs_2_0 dcl_position v0 mov oPos, v0 }; ZEnable = 1; } }\n"
                      "vertexshader v = asm { vs_1_1 };\n");
  EXPECT_EQ(p->codes(), "E9001@1:35 E9001@2:18");
  EXPECT_EQ(p->ast.techniques[0]->passes[0]->states.size(), 2u);  // parsing went on
}

TEST(FrontendParser, TechniqueErrors) {
  EXPECT_EQ(parse_only("technique { p0 {} }")->codes(), "E2001@1:13");
  EXPECT_EQ(parse_only("technique { pass { ZEnable true; } }")->codes(), "E2001@1:28");
  EXPECT_EQ(parse_only("tEchnique10 {}")->codes(), "E2004@1:1");
}

TEST(FrontendParser, FxGroups) {
  auto p = parse_only("fxgroup g1 < int k = 1; > { technique10 a { pass {} } technique11 b {} }\n");
  ASSERT_EQ(p->codes(), "");
  ASSERT_EQ(p->ast.groups.size(), 1u);
  EXPECT_EQ(p->ast.groups[0]->name, "g1");
  ASSERT_EQ(p->ast.techniques.size(), 2u);
  EXPECT_EQ(p->ast.techniques[1]->group, "g1");
  EXPECT_EQ(parse_only("fxgroup g {}")->codes(), "E2014@1:1");
  EXPECT_EQ(parse_only("fxgroup g { technique {} }")->codes(), "E2014@1:13");
}

TEST(FrontendParser, EveryErrorOfAFileIsReported) {
  auto p = parse_only("float a = ;\nfloat b = 1\nfloat c = 2;\nstruct { int x } s;\ntechnique { pass { A = ; } }\n");
  EXPECT_EQ(p->codes(), "E2002@1:11 E2001@3:1 E2001@4:16 E2002@5:24");
}

}  // namespace
}  // namespace fxr::fx
