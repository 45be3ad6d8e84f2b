// block_quad_masks compiled once per ISA (CMake defines FXR_ISA to the namespace). A row of
// the block is eight int64 lanes: each edge's values along the row are its value at the row's
// start plus edge_dx times 0..7, so a row costs an add per edge, an OR of the three and a sign
// test per lane; the scalar twin (coverage.cpp) evaluates each quad's four corners apart.
// Both compute exact integers, so they agree bit for bit. GCC leaves the plain loop scalar
// (it does not turn the sign tests into a bit mask), hence the intrinsics per ISA.
#include <cstdint>
#include <cstring>

#if defined(__SSE4_2__)
#include <immintrin.h>
#endif

#include "raster/coverage.h"

#ifndef FXR_ISA
#error "coverage_isa.cpp is compiled per ISA with FXR_ISA defined"
#endif

namespace fxr::raster::FXR_ISA {

namespace {

// Bit i set where lane i (pixel bx + i of the row) has all three edges >= 0, i.e. where the
// OR of the three values has no sign bit: one compare or sign-bit move per vector.
struct RowEdges {
#if defined(__AVX512F__)
  __m512i e[3], step[3];
  void init(const int64_t origin[3], const int64_t dx[3], const int64_t dy[3]) {
    const __m512i idx = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
    for (int k = 0; k < 3; ++k) {
      e[k] = _mm512_add_epi64(_mm512_set1_epi64(origin[k]),
                              _mm512_mullo_epi64(_mm512_set1_epi64(dx[k]), idx));
      step[k] = _mm512_set1_epi64(dy[k]);
    }
  }
  unsigned inside_and_step() {
    const __m512i any = _mm512_or_si512(_mm512_or_si512(e[0], e[1]), e[2]);
    for (int k = 0; k < 3; ++k) e[k] = _mm512_add_epi64(e[k], step[k]);
    return _mm512_cmpge_epi64_mask(any, _mm512_setzero_si512());
  }
#elif defined(__AVX2__)
  __m256i e[3][2], step[3];
  void init(const int64_t origin[3], const int64_t dx[3], const int64_t dy[3]) {
    for (int k = 0; k < 3; ++k) {
      for (int h = 0; h < 2; ++h) {
        const int64_t b = origin[k] + dx[k] * 4 * h;
        e[k][h] = _mm256_set_epi64x(b + 3 * dx[k], b + 2 * dx[k], b + dx[k], b);
      }
      step[k] = _mm256_set1_epi64x(dy[k]);
    }
  }
  unsigned inside_and_step() {
    unsigned sign = 0;
    for (int h = 0; h < 2; ++h) {
      const __m256i any = _mm256_or_si256(_mm256_or_si256(e[0][h], e[1][h]), e[2][h]);
      sign |= static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(any))) << (4 * h);
      for (int k = 0; k < 3; ++k) e[k][h] = _mm256_add_epi64(e[k][h], step[k]);
    }
    return ~sign & 0xffu;
  }
#elif defined(__SSE4_2__)
  __m128i e[3][4], step[3];
  void init(const int64_t origin[3], const int64_t dx[3], const int64_t dy[3]) {
    for (int k = 0; k < 3; ++k) {
      for (int h = 0; h < 4; ++h) {
        const int64_t b = origin[k] + dx[k] * 2 * h;
        e[k][h] = _mm_set_epi64x(b + dx[k], b);
      }
      step[k] = _mm_set1_epi64x(dy[k]);
    }
  }
  unsigned inside_and_step() {
    unsigned sign = 0;
    for (int h = 0; h < 4; ++h) {
      const __m128i any = _mm_or_si128(_mm_or_si128(e[0][h], e[1][h]), e[2][h]);
      sign |= static_cast<unsigned>(_mm_movemask_pd(_mm_castsi128_pd(any))) << (2 * h);
      for (int k = 0; k < 3; ++k) e[k][h] = _mm_add_epi64(e[k][h], step[k]);
    }
    return ~sign & 0xffu;
  }
#else
  int64_t e[3][8], step[3];
  void init(const int64_t origin[3], const int64_t dx[3], const int64_t dy[3]) {
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < 8; ++i) e[k][i] = origin[k] + dx[k] * i;
      step[k] = dy[k];
    }
  }
  unsigned inside_and_step() {
    unsigned bits = 0;
    for (int i = 0; i < 8; ++i) {
      bits |= ((e[0][i] | e[1][i] | e[2][i]) >= 0 ? 1u : 0u) << i;
      for (int k = 0; k < 3; ++k) e[k][i] += step[k];
    }
    return bits;
  }
#endif
};

}  // namespace

void block_quad_masks(const TriangleSetup& t, int bx, int by, int x0, int y0, int x1, int y1,
                      uint8_t masks[16]) {
  int64_t origin[3];
  for (int k = 0; k < 3; ++k) origin[k] = t.edge_c[k] + t.edge_dx[k] * bx + t.edge_dy[k] * by;
  RowEdges rows;
  rows.init(origin, t.edge_dx, t.edge_dy);
  // The rectangle's columns as a bit mask of the row, its rows as a range.
  const unsigned cols = (0xffu << (x0 - bx)) & (0xffu >> (7 - (x1 - bx)));
  const int r0 = y0 - by, r1 = y1 - by;
  unsigned row_bits[8];
  for (int r = 0; r < 8; ++r) {
    const unsigned bits = rows.inside_and_step();
    row_bits[r] = r >= r0 && r <= r1 ? bits & cols : 0u;
  }
  for (int qr = 0; qr < 4; ++qr) {
    const unsigned top = row_bits[2 * qr], bottom = row_bits[2 * qr + 1];
    for (int qc = 0; qc < 4; ++qc) {
      masks[4 * qr + qc] =
          static_cast<uint8_t>((top >> (2 * qc) & 3u) | (bottom >> (2 * qc) & 3u) << 2);
    }
  }
}

}  // namespace fxr::raster::FXR_ISA
