// Arrays as fxc sees them, each case a small .shader_test run end to end (compile at
// ps_2_0, draw, probe): arrays of arrays (vkd3d nested-arrays, array-size-expr,
// initializer-local-array, initializer-struct, entry-point-semantics) and array sizes folded
// from constants that only the checker can evaluate (array-dimension, array-size-expr).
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
    EXPECT_EQ(b.status, BlockStatus::Passed)
        << name << " line " << b.line << " [" << b.section << "]: " << b.message;
}

}  // namespace

TEST(ShaderSemanticsArrays, ArraysOfArraysKeepTheirShape) {
  // T a[2][3] is two T[3]: a[1][2] is element 5, a[2] is out of bounds, a uniform float
  // c[2][3] takes six registers in element order, and an unsized first dimension is sized
  // from the initializer in whole T[3].
  expect_all_pass("nested", R"(
[pixel shader]
float4 main() : sv_target
{
    float4 a[2][3] = {
        11, 12, 13, 14, 21, 22, 23, 24, 31, 32, 33, 34,
        41, 42, 43, 44, 51, 52, 53, 54, 61, 62, 63, 64,
    };
    return a[1][2] + a[0][1];
}

[test]
draw quad
probe (0, 0) rgba (82, 84, 86, 88)

[pixel shader fail]
uniform float4 color[2][3];

float4 main() : sv_target
{
    return color[2][1];
}

[pixel shader]
uniform float color[2][3];

float4 main() : sv_target
{
    return float4(color[1][0], color[0][0], color[1][2], color[0][2]);
}

[test]
uniform  0 float4 0.1 0.0 0.0 0.0
uniform  4 float4 0.2 0.0 0.0 0.0
uniform  8 float4 0.3 0.0 0.0 0.0
uniform 12 float4 0.4 0.0 0.0 0.0
uniform 16 float4 0.5 0.0 0.0 0.0
uniform 20 float4 0.6 0.0 0.0 0.0
draw quad
probe (0, 0) rgba (0.4, 0.1, 0.6, 0.3)

[pixel shader]
float4 main() : sv_target
{
    float2 arr[][3] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    return float4(arr[1][0], arr[1][2]);
}

[test]
draw quad
probe (0, 0) rgba (7, 8, 11, 12)
)",
                  7);
}

TEST(ShaderSemanticsArrays, StructsHoldAndFormArraysOfArrays) {
  // A struct member float4 m[3][2] and an array of structs s[2][2] index twice; the
  // struct array's dynamic-free copy keeps every element.
  expect_all_pass("nested-struct", R"(
[pixel shader]
struct stu
{
    float x;
    float4 m[3][2];
};

float4 main() : sv_target
{
    struct stu v = {
        1,
        11, 12, 13, 14, 21, 22, 23, 24,
        31, 32, 33, 34, 41, 42, 43, 44,
        51, 52, 53, 54, 61, 62, 63, 64,
    };
    struct stu w[2][2] = {v, v, v, v};
    w[1][0].m[2][1].x = 100;
    return w[1][0].m[2][1] + v.m[1][0].w;
}

[test]
draw quad
probe (0, 0) rgba (134, 96, 97, 98)
)",
                  2);
}

TEST(ShaderSemanticsArrays, ArraySizesFoldInTheChecker) {
  // fxc folds an array size that is a float (truncated), an element of a static const
  // array, or a member of a static const struct; a size that folds to zero is rejected.
  expect_all_pass("sizes", R"(
[pixel shader]
static const float sizes[3] = {0.5, 2.9, 4};
static const struct
{
    float f;
    float2x2 m[2];
} s = {0, 1, 1, 1, 1, 1, 1, 3.5, 1};

float4 main() : sv_target
{
    float a[4.1] = {1, 2, 3, 4};
    float b[sizes[1]] = {5, 6};
    float c[s.m[1]._21] = {7, 8, 9};
    return float4(a[3], b[1], c[2], 0);
}

[test]
draw quad
probe (0, 0) rgba (4, 6, 9, 0)

[pixel shader fail]
static const float sizes[3] = {0.5, 2.9, 4};

float4 main() : sv_target
{
    float b[sizes[0]];
    b[0] = 1;
    return b[0];
}
)",
                  3);
}

TEST(ShaderSemanticsArrays, WritesThroughARunTimeIndexSelectWithinTheElement) {
  // a[i][1] = x and s[i].b.y = x write the selected part of element i only (each element is
  // the same selection, one element further); nested arrays pass to functions and out
  // parameters whole.
  expect_all_pass("dynamic-write", R"(
[pixel shader]
uniform float idx;
struct S { float a; float2 b; };

float4 main() : sv_target
{
    float a[3][2] = {1, 2, 3, 4, 5, 6};
    S s[3] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    int i = (int)idx;
    a[i][1] = 10;
    s[i].b.y = 20;
    s[i].a += 100;
    return float4(a[1][1] + a[2][1], s[1].a, s[1].b.y, s[2].b.y);
}

[test]
uniform 0 float4 1 0 0 0
draw quad
probe (0, 0) rgba (16, 104, 20, 9)

[pixel shader]
float sum(float m[2][2]) { return m[0][0] + m[1][1]; }
void set(out float m[2][2]) { m[0][0] = 1; m[0][1] = 2; m[1][0] = 3; m[1][1] = 4; }

float4 main() : sv_target
{
    float m[2][2];
    set(m);
    return float4(sum(m), m[1][0], 0, 0);
}

[test]
draw quad
probe (0, 0) rgba (5, 3, 0, 0)
)",
                  4);
}

TEST(ShaderSemanticsArrays, LoadFetchesATexelAtShaderModel2And3) {
  // tex.Load(int3(x, y, mip)) at SM2/3 is an exact texel fetch: no filter (the sampler is
  // linear), no address mode (outside reads 0), the mip level chosen by the third
  // component; float locations truncate. A texture array element is a constant subscript,
  // and the texture read by Load has its register block after the samplers
  // (combined-samplers.shader_test:148).
  expect_all_pass("load", R"(
[sampler 0]
filter linear linear linear
address wrap wrap wrap

[srv 0]
size (2d, 1, 1)
7.0 7.0 7.0 7.0

[srv 1]
size (2d, 2, 2)
levels 2

1.0 2.0 3.0 4.0     5.0 6.0 7.0 8.0
9.0 10.0 11.0 12.0  13.0 14.0 15.0 16.0

0.5 0.25 0.125 1.0

[pixel shader]
Texture2D t;
sampler s;

float4 main() : sv_target
{
    return t.Load(int3(1, 1, 0)) + 1000 * t.Load(int3(0, 0, 1)) + 0 * tex2D(s, float2(0, 0));
}

[test]
draw quad
probe (0, 0) rgba (513, 264, 140, 1016)

[pixel shader]
Texture2D t;
sampler s;

float4 main() : sv_target
{
    return t.Load(float3(1.9, 0.2, 0)) + 100 * t.Load(int3(2, 0, 0)) + 10 * t.Load(int3(0, 0, 2))
           + 0 * tex2D(s, float2(0, 0));
}

[test]
draw quad
probe (0, 0) rgba (5, 6, 7, 8)

[pixel shader]
Texture2D t[2];

float4 main() : sv_target
{
    return t[0].Load(int3(0, 0, 0)) + 10 * t[1].Load(int3(1, 0, 0));
}

[test]
draw quad
probe (0, 0) rgba (57, 67, 77, 87)
)",
                  6);
}
