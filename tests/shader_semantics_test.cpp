// Compiler and interpreter semantics that the vkd3d corpus exposed, each as a small
// .shader_test run end to end (compile at ps_2_0, draw, probe) so a regression shows here
// with its cause, not only as a lower corpus count.
#include <gtest/gtest.h>

#include <string>

#include "host/shader_test.h"

using fxr::host::BlockStatus;
using fxr::host::run_shader_test_text;
using fxr::host::ShaderTestOptions;
using fxr::host::ShaderTestResult;

namespace {

// Every block of `text` passes (a `fail` shader passes when it is rejected).
void expect_all_pass(const char* name, const char* text, size_t blocks) {
  ShaderTestResult r = run_shader_test_text(name, text, ShaderTestOptions{});
  EXPECT_EQ(r.blocks.size(), blocks) << name;
  for (const auto& b : r.blocks)
    EXPECT_EQ(b.status, BlockStatus::Passed) << name << " line " << b.line << " [" << b.section << "]: " << b.message;
}

}  // namespace

TEST(ShaderSemantics, ElementwiseIntrinsicsTakeTheSmallestMatrix) {
  // float2x3 with float3x2 is float2x2 (not an error as for operators); a matrix with a
  // vector is rejected.
  expect_all_pass("elementwise", R"(
[pixel shader]
float4 main() : sv_target
{
    float2x3 a = {1, 2, 3, 4, 5, 6};
    float3x2 b = {6, 5, 4, 3, 2, 1};
    float3x4 c = 5.5;
    float2x2 r = clamp(b, a, c) + max(a, b);
    return float4(r);
}

[test]
draw quad
probe (0, 0) rgba (11.5, 10.0, 8.0, 10.0)

[pixel shader fail]
float4 main() : sv_target
{
    float2x2 a = {1, 2, 3, 4};
    float4 b = {4, 3, 2, 1};
    return float4(max(a, b));
}
)",
                  3);
}

TEST(ShaderSemantics, CastOfAnLValueStoresThroughTheCastType) {
  // `(int4) f = v` truncates v to int4 and stores it in f; only the outermost cast's base
  // type counts; a swizzle of a cast is writable.
  expect_all_pass("lhs-cast", R"(
[pixel shader]
float4 main() : sv_target
{
    float4 f = 0, g = 0;
    (int4) f = float4(-1.5, -2.3, 4.7, 0.4);
    ((float3)((int4) g).xyz).xy = float2(1.4, 2.8);
    return f + g;
}

[test]
draw quad
probe (0, 0) rgba (0.4, 0.8, 4.0, 0.0) 4

[pixel shader fail]
float4 main() : sv_target
{
    float p[2] = {-1, -2}, q[2] = {1.5, 2.5};
    (int[2]) p = q;
    return p[0];
}
)",
                  3);
}

TEST(ShaderSemantics, FxcRejections) {
  // lit takes scalars; dst no matrices; [unroll] with [loop]; a const local without a
  // value; a uniform default value that reads a variable.
  expect_all_pass("rejections", R"(
[pixel shader fail]
uniform float4 u;
float4 main() : sv_target { return lit(u.xy, u.y, u.z); }

[pixel shader fail]
float4 main() : sv_target { float4x1 m = 0; return dst(m, m); }

[pixel shader fail]
float4 main() : sv_target
{
    float r = 0;
    [loop] [unroll(1)] for (int i = 0; i < 10; ++i) r += 1;
    return r;
}

[pixel shader fail]
float4 main() : sv_target { const float f; return 0; }

[pixel shader fail]
float a = 7;
float4 b = {1, 2, a, 4};
float4 main() : sv_target { return b; }

[pixel shader]
static const float a = 7;
float4 b = {1, 2, a, 4};
float4 main() : sv_target { return dst(2.0, float4(1, 2, 3, 4)) + lit(1, 2, 3); }
)",
                  6);
}

TEST(ShaderSemantics, AttributeAloneOnALineIsShaderText) {
  // `[branch]` on its own line is HLSL, not a section header; doubled or contradicting
  // attributes are rejected.
  expect_all_pass("attributes", R"(
[pixel shader]
uniform float4 u;
float4 main() : sv_target
{
    [branch]
    if (u.x > 0.0)
        return float4(0.1, 0.2, 0.3, 0.4);
    return float4(0.9, 0.8, 0.7, 0.6);
}

[test]
uniform 0 float4 1 0 0 0
draw quad
probe (0, 0) rgba (0.1, 0.2, 0.3, 0.4)

[pixel shader fail]
uniform float4 u;
float4 main() : sv_target
{
    [branch] [flatten]
    if (u.x > 0.0)
        return 1;
    return 0;
}
)",
                  3);
}

TEST(ShaderSemantics, DeclaratorStateBlocksFollowFxc) {
  // Any declarator may carry a state block (ignored at SM2/3), or one block per component;
  // unknown names are const int, calls must resolve, indices are literals.
  expect_all_pass("state-blocks", R"(
[pixel shader]
float4 arr[3];
float2 v { {}, { Filter = ANISOTROPIC; } };
sampler sams[2][2] { {}, {}, {}, {} };
DepthStencilState d { RandomField = foobar.x; Other = arr[90]; dogs[3] = {1, {2}, any}; };
float4 main() : sv_target
{
    float zero = 0;
    float b { foo = bar; foo = zero++; };
    return float4(0, 1, zero, 1);
}

[test]
draw quad
probe (0, 0) rgba (0, 1, 0, 1)

[pixel shader fail]
float2 arr[2] { {}, {} };
float4 main() : sv_target { return 0; }

[pixel shader fail]
sampler sams[2] { {}, {}, };
float4 main() : sv_target { return 0; }

[pixel shader fail]
sampler s { cat = fun(); };
float4 main() : sv_target { return 0; }

[pixel shader fail]
DepthStencilState d { RandomField = foobar.y; };
float4 main() : sv_target { return 0; }

[pixel shader fail]
DepthStencilState d { RandomField = foobar[2]; };
float4 main() : sv_target { return 0; }

[pixel shader fail]
sampler s { dogs[3 + 4] = 10; };
float4 main() : sv_target { return 0; }
)",
                  8);
}

TEST(ShaderSemantics, AggregateConversionsAndMatrixCasts) {
  // Arrays and structs convert into one another when their components match in number and
  // kind; a cast from a general matrix, or into an Nx1 or general one, cannot truncate.
  expect_all_pass("aggregates", R"(
[pixel shader]
struct apple { float3 aa; float bb; };
float4 main() : sv_target
{
    float f[4] = {1, 2, 3, 4};
    struct apple a;
    a = f;
    float1x4 m = {5, 6, 7, 8};
    int3 v = (int1x3) m;
    float4x1 c = {9, 10, 11, 12};
    int w[3] = (int[3]) c;
    return float4(a.aa, a.bb) + float4(v, w[2]);
}

[test]
draw quad
probe (0, 0) rgba (6, 8, 10, 15)

[pixel shader fail]
float4 main() : sv_target
{
    int a[4] = {1, 2, 3, 4};
    float b[4];
    b = a;
    return b[0];
}

[pixel shader fail]
float4 main() : sv_target
{
    float2x2 m = {1, 2, 3, 4};
    float3 v = (float3) m;
    return v.x;
}

[pixel shader fail]
float4 main() : sv_target
{
    float4 v = {1, 2, 3, 4};
    float3x1 m = (float3x1) v;
    return m._11;
}
)",
                  5);
}

TEST(ShaderSemantics, PatchesAreConstArrays) {
  // Outside tessellation InputPatch<T, N> is a const T[N]: readable, not writable, needs a
  // value when local, and no pixel shader parameter.
  expect_all_pass("patches", R"(
[pixel shader]
InputPatch<float, 2> patch;
float4 main() : sv_target { return patch[1]; }

[test]
uniform 0 float 1
uniform 4 float 2
draw quad
probe (0, 0) rgba (2.0, 2.0, 2.0, 2.0)

[pixel shader fail]
float data[2];
float4 main() : sv_target
{
    OutputPatch<float, 2> patch = data;
    patch[0] = 3;
    return patch[0];
}

[pixel shader fail]
float4 main() : sv_target { InputPatch<float, 2> patch; return 0; }

[pixel shader fail]
float4 main(InputPatch<float4, 2> patch) : sv_target { return 0; }
)",
                  5);
}

TEST(ShaderSemantics, StructInheritanceAndScalarTranspose) {
  // `struct c : b` starts with b's fields; a field of the derived struct shadows the base's;
  // transpose of a scalar is the scalar.
  expect_all_pass("inheritance", R"(
[pixel shader]
struct a { float4 aa; float4 bb; };
struct b : a { float4 cc; };
struct c : b { float4 bb; };
c data;
float4 main() : sv_target { return data.aa + data.bb + data.cc + transpose(5); }

[test]
uniform 0  float4 1 0 0 0
uniform 4  float4 0 2 0 0
uniform 8  float4 0 0 3 0
uniform 12 float4 0 0 0 4
draw quad
probe (0, 0) rgba (6, 5, 8, 9)
)",
                  2);
}

TEST(ShaderSemantics, SingleCbufferAndColumnMatrixReturn) {
  // `single` before cbuffer is an ignored fx_5_0 modifier unless a type has that name; a
  // float4 does not truncate into a float3x1 return value.
  expect_all_pass("single", R"(
[pixel shader]
single cbuffer cb
{
    float4 single;
};
float4 main() : sv_target { return single; }

[test]
uniform 0 float4 1.0 2.0 3.0 4.0
draw quad
probe (0, 0) rgba (1.0, 2.0, 3.0, 4.0)

[pixel shader fail]
typedef float4 single;
single cbuffer cb { float4 var; };
float4 main() : sv_target { return var; }

[pixel shader fail]
float3x1 func() { return float4(0.4, 0.3, 0.2, 0.1); }
float4 main() : sv_target { return float4(func(), 0.0); }
)",
                  4);
}

TEST(ShaderSemantics, UntypedSamplerHasOneDimension) {
  // An untyped `sampler` takes the dimension of its lookups; two dimensions are an error.
  expect_all_pass("sampler-dimension", R"(
[pixel shader fail]
sampler s;
float4 main() : sv_target { return tex2D(s, float2(0.0, 0.0)) + tex3D(s, float3(0.0, 0.0, 0.0)); }

[pixel shader]
sampler s;
float4 main() : sv_target { return tex2D(s, float2(0.0, 0.0)) + tex2D(s, float2(0.5, 0.0)); }
)",
                  2);
}

TEST(ShaderSemantics, UnsizedArrayCopiesItsInitializerSize) {
  // `float4 b[] = a;` is a float4[2] when a is one; a scalar cannot size an array.
  expect_all_pass("implicit-size", R"(
[pixel shader]
float4 main() : sv_target
{
    float4 arr1[2] = {1, 2, 3, 4, 5, 6, 7, 8};
    float4 arr2[] = arr1;
    return arr2[1];
}

[test]
draw quad
probe (0, 0) rgba (5.0, 6.0, 7.0, 8.0)

[pixel shader fail]
float4 main() : sv_target
{
    float x = 1;
    float arr[] = x;
    return arr[0];
}
)",
                  3);
}

TEST(ShaderSemantics, LocalStructsHoldTexturesWhereTheirTypeHasThem) {
  // fxc: a local struct with a texture member takes the texture in its brace list; it
  // converts to another struct whose scalars and objects line up (the scalars' kinds
  // matching for an implicit conversion); an object where the type has a scalar is an error.
  expect_all_pass("struct-objects", R"(
[pixel shader]
Texture2D tex;

struct apple
{
    int2 aa;
    Texture2D bb;
    float cc;
};

struct banana
{
    int aa[2];
    Texture2D bb;
    float cc;
};

float4 fun(struct banana b)
{
    return b.cc + b.aa[1];
}

float4 main() : sv_target
{
    struct apple a = {1, 2, tex, 5};
    return fun(a);
}

[test]
draw quad
probe (0, 0) rgba (7, 7, 7, 7)

[pixel shader fail]
Texture2D tex;

struct apple
{
    int2 aa;
    Texture2D bb;
    float cc;
};

float4 main() : sv_target
{
    struct apple a = {1, tex, 2, 5};
    return a.cc;
}
)",
                  3);
}

TEST(ShaderSemantics, HexLiteralsBeyondIntAreUnsigned) {
  // As in C, 0xfffffffe does not fit int and is a uint (fxc compiles it into a uint at
  // shader model 1-3, where the value stays 4294967294 as a float); a decimal literal stays
  // signed, so 3000000000 into a uint is a negative constant and rejected.
  expect_all_pass("hex", R"(
[pixel shader]
float4 main() : sv_target
{
    uint u = 0xfffffffe;
    return float4((float)u - 4294967040.0, 0xff, 0, 0);
}

[test]
draw quad
probe (0, 0) rgba (256, 255, 0, 0)

[pixel shader fail]
float4 main() : sv_target
{
    uint x = 3000000000;
    return float4(x, 0.0, 0.0, 0.0);
}
)",
                  3);
}

TEST(ShaderSemantics, OverloadsPreferTheSameKindWhenTruncating) {
  // int2 into func(int) drops a component; into func(uint) it also changes kind: fxc
  // calls func(int) (and func(uint) for a uint2).
  expect_all_pass("overload-kind", R"(
[pixel shader]
float func(int arg) { return 0.25; }
float func(uint arg) { return 0.5; }

float4 main() : sv_target
{
    return float4(func(int2(1, 1)), func(uint2(1, 1)), 0, 0);
}

[test]
draw quad
probe (0, 0) rgba (0.25, 0.5, 0, 0)
)",
                  2);
}

TEST(ShaderSemantics, Float1IsNotFloatWhereFxcSaysSo) {
  // float and float1 overloads are two functions (a call of either is ambiguous); an int1
  // is not a subscript; a float1 does not mix with a matrix in step, nor go to dst; as a
  // value it is a scalar.
  expect_all_pass("float1", R"(
[pixel shader]
void func(float arg) {}
void func(float1 arg) {}

float4 main() : sv_target
{
    float1 a = {2};
    float4 v = {1, 2, 3, 4};
    return v * a + step(a, 3);
}

[test]
draw quad
probe (0, 0) rgba (3, 5, 7, 9)

[pixel shader fail]
void func(float arg) {}
void func(float1 arg) {}

float4 main() : sv_target
{
    float1 x = {1.0};
    func(x);
    return 1.0;
}

[pixel shader fail]
float4 main() : sv_target
{
    float4 vec = {0, 1, 2, 3};
    int1 idx = {3};
    return vec[idx];
}

[pixel shader fail]
float4 main() : sv_target
{
    float2x2 a = {1, 2, 3, 4};
    float1 b = {3};
    step(a, b);
    return 0;
}

[pixel shader fail]
float4 main() : sv_target
{
    float1 b = 0;
    return dst(b, b);
}
)",
                  6);
}

TEST(ShaderSemantics, TypedefsKeepTheMajorityTheyWereMadeUnder) {
  // A typedef made under #pragma pack_matrix(row_major) stays row_major after a later
  // pragma, and column_major on it is an error; an array typedef made without a pragma
  // stays column_major; `options: column-major row-major` is column-major.
  expect_all_pass("typedef-majority", R"(
[pixel shader]
#pragma pack_matrix(row_major)
typedef float2x2 mat_t;
#pragma pack_matrix(column_major)
uniform mat_t m;

float4 main() : sv_target
{
    return float4(m[0], m[1]);
}

[test]
uniform  0 float4 0.1 0.2 0.0 0.0
uniform  4 float4 0.3 0.4 0.0 0.0
draw quad
probe (0, 0) rgba (0.1, 0.2, 0.3, 0.4)

[pixel shader fail]
#pragma pack_matrix(row_major)
typedef float2x2 mat_t;
uniform column_major mat_t m;

float4 main() : sv_target
{
    return 0;
}

[pixel shader]
typedef float2x2 myarray_t[2];
#pragma pack_matrix(row_major)
uniform myarray_t a;

float4 main() : sv_target
{
    return float4(a[0][0], a[1][1]);
}

[test]
uniform  0 float4 0.3 0.0 0.0 0.0
uniform  4 float4 0.4 0.0 0.0 0.0
uniform  8 float4 0.0 0.5 0.0 0.0
uniform 12 float4 0.0 0.6 0.0 0.0
draw quad
probe (0, 0) rgba (0.3, 0.4, 0.5, 0.6)

[require]
options: column-major row-major

[pixel shader]
uniform float2x2 m;

float4 main() : sv_target
{
    return float4(m[0], m[1]);
}

[test]
uniform  0 float4 0.1 0.2 0.0 0.0
uniform  4 float4 0.3 0.4 0.0 0.0
draw quad
probe (0, 0) rgba (0.1, 0.3, 0.2, 0.4)
)",
                  7);
}

TEST(ShaderSemantics, AnObjectInAUniformDefaultIsAVariableRead) {
  // fxc drops nothing silently outside effects: {tex, 4} as a uniform struct's default
  // value reads the variable tex.
  expect_all_pass("default-object", R"(
[pixel shader fail]
Texture2D tex;
struct
{
    Texture2D t;
    float a;
} apple = {tex, 4};

float4 main() : sv_target
{
    return 0;
}
)",
                  1);
}

TEST(ShaderSemantics, OverloadsRankConversionsWorstKindFirst) {
  // fxc compares the overloads' conversions kind by kind, the worst first: one dropped
  // component loses to three widened scalars; a float widened to float2 beats float to
  // half; a vector and a matrix of as many components tie (ambiguous), and so does an int
  // literal between int and uint.
  expect_all_pass("overload-rank", R"(
[pixel shader]
float f(float3 a, float3 b, float3 c, float3 d) { return 1.0; }
float f(float a, float b, float c, float d) { return 2.0; }
float g(half x) { return 10.0; }
float g(float2 x) { return 20.0; }

float4 main() : sv_target
{
    float x = 10.0;
    float3 y = 20.0;
    return float4(f(x, x, x, y), g(x), 0, 0);
}

[test]
draw quad
probe (0, 0) rgba (1, 20, 0, 0)

[pixel shader fail]
float4 func(float2x2 x) { return 2.0; }
float4 func(float4 x) { return 1.0; }

float4 main() : sv_target
{
    return func(float4(0, 0, 0, 0));
}

[pixel shader fail]
float func(int arg) { return 1.0; }
float func(uint arg) { return 2.0; }

float4 main() : sv_target
{
    return func(3);
}
)",
                  4);
}

TEST(ShaderSemantics, UserFunctionsOverloadAnIntrinsic) {
  // A user max(float2, float3) takes max(0.1, 0.2); max(float2, float2), which it cannot
  // take, is the intrinsic.
  expect_all_pass("intrinsic-override", R"(
[pixel shader]
float2 max(float2 a, float3 b)
{
    return a + b.xy;
}

float4 main() : sv_target
{
    return float4(max(0.1, 0.2), max(float2(0.1, 0.2), float2(0.3, 0.4)));
}

[test]
draw quad
probe (0, 0) rgba (0.3, 0.3, 0.3, 0.4)
)",
                  2);
}
