// One pure function per lane op: the numeric rules of RULES.md live here, once.
//
// This file is #included inside a namespace by every interpreter translation unit (one per
// ISA, and the scalar twin), so each gets its own copy compiled for its own target and no
// inline function compiled for AVX-512 can be picked by the linker for an SSE caller. It must
// not include headers itself. Everything is branch-free selects over IEEE single-precision
// operations, so the compiler can vectorise it and every ISA rounds identically.
// (Requires the includer to have included <cstdint> and <cstring>.)

static inline float bits_to_float(uint32_t u) {
  float f;
  __builtin_memcpy(&f, &u, 4);
  return f;
}
static inline uint32_t float_to_bits(float f) {
  uint32_t u;
  __builtin_memcpy(&u, &f, 4);
  return u;
}

static inline float lane_min(float a, float b) { return a < b ? a : b; }
static inline float lane_max(float a, float b) { return a > b ? a : b; }
static inline float lane_sat(float a) {
  // NaN -> 0, as D3D's saturate does: (a > 0 ? a : 0) maps NaN to 0.
  float t = a > 0.0f ? a : 0.0f;
  return t < 1.0f ? t : 1.0f;
}
static inline float lane_abs(float a) { return bits_to_float(float_to_bits(a) & 0x7fffffffu); }
static inline float lane_neg(float a) { return bits_to_float(float_to_bits(a) ^ 0x80000000u); }
static inline float lane_sqrt(float a) { return __builtin_sqrtf(a); }
static inline float lane_rcp(float a) { return 1.0f / a; }
// Division as SM1-3 hardware does it, a * rcp(b) with D3D9's "0 times anything is 0": the
// vkd3d corpus (native runs) has 0 / 0 = 0 in ps_2_0..ps_3_0 (float-comparison.shader_test),
// while 1 / 0 = +inf. Other quotients are IEEE's, correctly rounded.
static inline float lane_div(float a, float b) {
  float q = a / b;
  return ((a == 0.0f) & !(b != 0.0f)) ? 0.0f : q;
}
static inline float lane_rsq(float a) { return 1.0f / __builtin_sqrtf(a); }
static inline float lane_nrmrsq(float a) { return a > 0.0f ? 1.0f / __builtin_sqrtf(a) : 0.0f; }

// floor/ceil/trunc without libm and without float-to-int conversions (GCC does not
// if-convert a conversion under a select, which would keep these loops scalar): for
// |a| < 2^23, (|a| + 2^23) - 2^23 is |a| rounded to nearest (round-to-nearest is set on every
// fxr thread); stepping down when that overshoots gives trunc(|a|). Larger values, inf and
// NaN are already integers (or pass through).
static inline float lane_trunc(float a) {
  float ab = lane_abs(a);
  float r = (ab + 8388608.0f) - 8388608.0f;
  r = r > ab ? r - 1.0f : r;
  r = bits_to_float(float_to_bits(r) | (float_to_bits(a) & 0x80000000u));  // keeps -0
  return ab < 8388608.0f ? r : a;
}
// An integer-valued float with |v| < 2^22 as int32, through the bits of v + 1.5 * 2^23.
static inline int32_t small_float_to_int(float v) {
  return static_cast<int32_t>(float_to_bits(v + 12582912.0f)) - 0x4B400000;
}
static inline float lane_floor(float a) {
  float t = lane_trunc(a);
  return t > a ? t - 1.0f : t;
}
static inline float lane_ceil(float a) {
  float t = lane_trunc(a);
  return t < a ? t + 1.0f : t;
}
static inline float lane_frc(float a) { return a - lane_floor(a); }
// Round half to even via the 2^23 trick (valid under round-to-nearest, which every fxr
// thread sets explicitly).
static inline float lane_round(float a) {
  float ab = lane_abs(a);
  float r = (ab + 8388608.0f) - 8388608.0f;
  r = bits_to_float(float_to_bits(r) | (float_to_bits(a) & 0x80000000u));
  return ab < 8388608.0f ? r : a;
}

// 2^x: x = n + f with n = round(x), |f| <= 0.5; 2^f by its Taylor series to degree 7
// (truncation error < 6e-9, below half an ulp), 2^n applied in two steps so that results
// near the bottom of the range are formed (and flushed) correctly.
static inline float lane_exp2(float x) {
  float xc = x > 128.0f ? 128.0f : x;
  xc = xc < -150.0f ? -150.0f : xc;  // NaN passes both clamps
  // n = floor(xc + 1/2) without lane_floor's general path: |v| <= 150.5, so v + 1.5 * 2^23 lies
  // in [2^23, 2^24), where the spacing is 1, and rounds v to an integer whose value the sum's
  // low bits also hold; stepping down when that overshoots gives the floor. NaN stays NaN.
  const float v = xc + 0.5f;
  const float big = v + 12582912.0f;
  const float r = big - 12582912.0f;
  const bool over = r > v;
  float n = over ? r - 1.0f : r;
  int32_t ni = static_cast<int32_t>(float_to_bits(big)) - 0x4B400000;
  ni = over ? ni - 1 : ni;
  ni = n == n ? ni : 0;  // NaN: p is NaN already; keep the scale factors defined
  float f = xc - n;
  const float c1 = 0.693147180559945f, c2 = 0.240226506959101f, c3 = 0.0555041086648216f,
              c4 = 0.00961812910762848f, c5 = 0.00133335581464284f, c6 = 0.000154035303933816f,
              c7 = 1.52527338040598e-05f;
  float p = c7;
  p = p * f + c6;
  p = p * f + c5;
  p = p * f + c4;
  p = p * f + c3;
  p = p * f + c2;
  p = p * f + c1;
  p = p * f + 1.0f;
  int32_t n1 = ni >> 1, n2 = ni - n1;  // each within the normal exponent range
  float s1 = bits_to_float(static_cast<uint32_t>(n1 + 127) << 23);
  float s2 = bits_to_float(static_cast<uint32_t>(n2 + 127) << 23);
  return (p * s1) * s2;
}

// log2(x) = e + log2(m), m in [sqrt(1/2), sqrt(2)); log2(m) = 2/ln2 atanh(t), t = (m-1)/(m+1),
// by its odd series to t^11 (|t| < 0.172: error < 1e-9). Special values as IEEE log2:
// 0 (and denormals, read as 0) -> -inf, negative -> NaN, +inf -> +inf, NaN -> NaN.
static inline float lane_log2(float x) {
  uint32_t u = float_to_bits(x);
  int32_t e = static_cast<int32_t>((u >> 23) & 0xff) - 127;
  float m = bits_to_float((u & 0x007fffffu) | 0x3f800000u);
  bool big = m > 1.41421356f;
  m = big ? m * 0.5f : m;
  e = big ? e + 1 : e;
  float t = (m - 1.0f) / (m + 1.0f);
  float t2 = t * t;
  float s = 1.0f / 11.0f;
  s = s * t2 + 1.0f / 9.0f;
  s = s * t2 + 1.0f / 7.0f;
  s = s * t2 + 1.0f / 5.0f;
  s = s * t2 + 1.0f / 3.0f;
  s = s * t2 + 1.0f;
  float r = static_cast<float>(e) + (t * s) * 2.88539008177793f;
  // Special values by the exponent field: 0 (zero, denormal) gives -inf; all ones (inf, NaN)
  // gives x itself; then a negative x that is not a zero is NaN (-inf included; a NaN fails
  // x < 0 and stays x).
  const float inf = bits_to_float(0x7f800000u), nan = bits_to_float(0x7fc00000u);
  const uint32_t exponent_field = u & 0x7f800000u;
  r = exponent_field == 0 ? -inf : r;
  r = exponent_field == 0x7f800000u ? x : r;
  r = ((x < 0.0f) & (exponent_field != 0)) ? nan : r;  // '&': no short-circuit branch
  return r;
}

// D3D9 pow: exp2(y * log2(|x|)), with pow(x, 0) = 1 for every x.
static inline float lane_pow(float x, float y) {
  float r = lane_exp2(y * lane_log2(lane_abs(x)));
  return y == 0.0f ? 1.0f : r;
}

// sin/cos: k = round(x * 2/pi); r = x - k pi/2 in three parts (Cody-Waite); polynomials on
// [-pi/4, pi/4]; quadrant from k. Accurate to a few ulp for |x| < 1e5.
static inline void lane_sincos(float x, float* s_out, float* c_out) {
  float k = lane_round(x * 0.636619772367581f);
  float r = x - k * 1.5703125f;
  r = r - k * 4.83751296997070e-04f;
  r = r - k * 7.54978995489e-08f;
  float r2 = r * r;
  float sp = -1.9515295891e-4f;
  sp = sp * r2 + 8.3321608736e-3f;
  sp = sp * r2 - 1.6666654611e-1f;
  float sn = r + r * r2 * sp;
  float cp = 2.443315711809948e-5f;
  cp = cp * r2 - 1.388731625493765e-3f;
  cp = cp * r2 + 4.166664568298827e-2f;
  float cs = 1.0f - 0.5f * r2 + r2 * r2 * cp;
  float kk = k == k ? k : 0.0f;
  kk = lane_abs(kk) < 4194304.0f ? kk : 0.0f;
  int32_t q = small_float_to_int(kk) & 3;
  // quadrant q: (sin, cos) = (sn, cs), (cs, -sn), (-sn, -cs), (-cs, sn)
  bool swap = (q & 1) != 0, neg_s = (q & 2) != 0, neg_c = ((q + 1) & 2) != 0;
  float s = swap ? cs : sn;
  float c = swap ? sn : cs;
  s = neg_s ? -s : s;
  c = neg_c ? -c : c;
  bool bad = !(lane_abs(x) < 3.0e7f);  // inf, NaN, or beyond the reduction's range
  const float nan = bits_to_float(0x7fc00000u);
  *s_out = bad ? (x != x ? x : nan) : s;
  *c_out = bad ? (x != x ? x : nan) : c;
}
static inline float lane_sin(float x) {
  float s, c;
  lane_sincos(x, &s, &c);
  return s;
}
static inline float lane_cos(float x) {
  float s, c;
  lane_sincos(x, &s, &c);
  return c;
}

// atan on [0, 1] by a minimax polynomial in t = (a - 1)/(a + 1) around pi/4 region split;
// atan2 builds the full angle from the quadrant.
static inline float lane_atan01(float a) {  // a in [0, 1]
  bool hi = a > 0.41421356f;                // tan(pi/8)
  float t = hi ? (a - 1.0f) / (a + 1.0f) : a;
  float t2 = t * t;
  float p = 8.05374449538e-2f;
  p = p * t2 - 1.38776856032e-1f;
  p = p * t2 + 1.99777106478e-1f;
  p = p * t2 - 3.33329491539e-1f;
  float r = t + t * t2 * p;
  return hi ? r + 0.785398163397448f : r;
}
static inline float lane_atan2(float y, float x) {
  float ax = lane_abs(x), ay = lane_abs(y);
  float mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  float a = mx > 0.0f ? mn / mx : 0.0f;
  float r = lane_atan01(a);
  r = ay > ax ? 1.57079632679490f - r : r;
  r = x < 0.0f ? 3.14159265358979f - r : r;
  r = y < 0.0f ? -r : r;
  bool nan_in = x != x || y != y;
  return nan_in ? x + y : r;
}
static inline float lane_sign(float a) { return a > 0.0f ? 1.0f : (a < 0.0f ? -1.0f : 0.0f); }
static inline float lane_isnan(float a) { return a != a ? 1.0f : 0.0f; }
static inline float lane_isinf(float a) { return lane_abs(a) == bits_to_float(0x7f800000u) ? 1.0f : 0.0f; }

// ---- the Fast precision's approximations (interp/approximate.h) ----------------------------
// Coefficients: minimax fits (Remez) made for these ranges; errors as stated in opcodes.def.

// 1/sqrt(a) for a > 0 from the classic estimate 0x5f375a86 - bits/2 and two Newton steps;
// 0, negative and NaN give 0 (as nrmrsq), +inf gives 0.
static inline float lane_nrmrsq_fast(float a) {
  float y = bits_to_float(0x5f375a86u - (float_to_bits(a) >> 1));
  float h = 0.5f * a;
  y = y * (1.5f - h * y * y);
  y = y * (1.5f - h * y * y);
  const float inf = bits_to_float(0x7f800000u);
  y = a == inf ? 0.0f : y;
  return a > 0.0f ? y : 0.0f;
}

// 2^x = 2^n 2^f, n = round(x), |f| <= 1/2, 2^f by a degree-4 polynomial.
static inline float lane_exp2_fast(float x) {
  float xc = x > 128.0f ? 128.0f : x;
  xc = xc < -150.0f ? -150.0f : xc;  // NaN passes both clamps
  float n = lane_floor(xc + 0.5f);
  float f = xc - n;
  float p = 0.009685711446219806f;
  p = p * f + 0.05592202568630888f;
  p = p * f + 0.2402186549345061f;
  p = p * f + 0.6931210358591873f;
  p = p * f + 1.000000151080806f;
  float ns = n == n ? n : 0.0f;
  int32_t ni = small_float_to_int(ns);
  int32_t n1 = ni >> 1, n2 = ni - n1;
  float s1 = bits_to_float(static_cast<uint32_t>(n1 + 127) << 23);
  float s2 = bits_to_float(static_cast<uint32_t>(n2 + 127) << 23);
  return (p * s1) * s2;
}

// log2(x) = e + u g(u), m = 1 + u in [3/4, 3/2), g a degree-5 polynomial; special values as
// lane_log2.
static inline float lane_log2_fast(float x) {
  uint32_t u = float_to_bits(x);
  int32_t e = static_cast<int32_t>((u >> 23) & 0xff) - 127;
  float m = bits_to_float((u & 0x007fffffu) | 0x3f800000u);
  bool big = m > 1.5f;
  m = big ? m * 0.5f : m;
  e = big ? e + 1 : e;
  float t = m - 1.0f;
  float g = -0.15623731400571908f;
  g = g * t + 0.29764354326612097f;
  g = g * t - 0.369448203236417f;
  g = g * t + 0.4810621566349644f;
  g = g * t - 0.7211674083474792f;
  g = g * t + 1.4426932182658296f;
  float r = static_cast<float>(e) + t * g;
  const float inf = bits_to_float(0x7f800000u), nan = bits_to_float(0x7fc00000u);
  bool zero_or_denormal = (u & 0x7f800000u) == 0;
  r = zero_or_denormal ? -inf : r;
  r = x == inf ? inf : r;
  r = ((x < 0.0f) & !zero_or_denormal) ? nan : r;
  r = x != x ? x : r;
  return r;
}

static inline float lane_pow_fast(float x, float y) {
  float r = lane_exp2_fast(y * lane_log2_fast(lane_abs(x)));
  return y == 0.0f ? 1.0f : r;
}
