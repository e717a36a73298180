#include "pair_collect.hpp"

#include <immintrin.h>

namespace psy::detail {

namespace {

// The contact state of one pair from |x_j - x_i|^2 and r_i + r_j (touch).
[[gnu::always_inline]] inline unsigned char pair_state(double dist2, double touch, double near2) {
  const bool apart = !(dist2 > 0.0);
  const bool contact = (dist2 < touch * touch) & !apart;
  const bool near = (dist2 < near2) & !apart;
  return static_cast<unsigned char>((contact ? pair_touching : 0) |
                                    ((contact | near) ? pair_interacting : 0));
}

// A pair's new state: a pair that separated since the last step drops its stick-slip history.
[[gnu::always_inline]] inline void set_state(unsigned char now, std::size_t p,
                                             unsigned char* __restrict state,
                                             Vec3* __restrict history) {
  if ((state[p] & pair_touching) && !(now & pair_touching)) history[p] = Vec3::Zero();
  state[p] = now;
}

// Separations of a group as structure of arrays (the loop vectorises), then the interacting
// pairs into their slots. Every pair is written to the next free slot, which is kept only when
// the pair interacts (about half do: a branch would be mispredicted about every other pair).
// The state changes seldom, so it is compared, not stored, for every pair.
template <bool OneRadius>
[[gnu::always_inline]] inline int collect(const PairGroup& g, const double* __restrict x,
                                          const double* __restrict r, double one_touch,
                                          double near2, unsigned char* __restrict state,
                                          Vec3* __restrict history, ContactBatch& __restrict b,
                                          int c) {
  alignas(64) double dx[pair_state_group], dy[pair_state_group], dz[pair_state_group];
  alignas(64) double dist2[pair_state_group];
  unsigned char now[pair_state_group];
  const std::uint32_t* __restrict first = g.first;
  const std::uint32_t* __restrict second = g.second;
  for (int t = 0; t < g.count; ++t) {
    // 32-bit offsets (the vectoriser gathers with them): fine below 1.4e9 particles.
    const std::uint32_t i = 3 * first[t], j = 3 * second[t];
    dx[t] = x[j] - x[i], dy[t] = x[j + 1] - x[i + 1], dz[t] = x[j + 2] - x[i + 2];
    dist2[t] = dx[t] * dx[t] + dy[t] * dy[t] + dz[t] * dz[t];
    now[t] = pair_state(dist2[t], OneRadius ? one_touch : r[first[t]] + r[second[t]], near2);
  }
  for (int t = 0; t < g.count; ++t) {
    const std::size_t k = g.k0 + t, p = g.halo ? g.halo[k] : k;
    const bool mine = second[t] < g.second_end;
    if (now[t] != state[p] && mine) [[unlikely]] set_state(now[t], p, state, history);
    b.pair[c] = static_cast<std::uint32_t>(p);
    b.item[c] = static_cast<std::uint32_t>(k);
    b.i[c] = first[t], b.j[c] = second[t];
    b.dx[c] = dx[t], b.dy[c] = dy[t], b.dz[c] = dz[t], b.gap[c] = dist2[t];
    c += (now[t] & pair_interacting) & mine;
  }
  return c;
}

}  // namespace

__attribute__((target_clones("default", "arch=x86-64-v3"))) int collect_pairs_generic(
    const PairGroup& g, const double* __restrict x, const double* __restrict r, double touch,
    double near2, unsigned char* __restrict state, Vec3* __restrict history,
    ContactBatch& __restrict b, int c) {
  if (touch > 0.0) return collect<true>(g, x, r, touch, near2, state, history, b, c);
  return collect<false>(g, x, r, touch, near2, state, history, b, c);
}

namespace {

#define PSY_AVX512 __attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,popcnt")))
// Eight (x, y, z, unused) rows into the vectors of their x, y and z.
PSY_AVX512 inline void transpose(const __m256d (&d)[8], __m512d& x, __m512d& y, __m512d& z) {
  __m512d two[4];  // rows 2m and 2m + 1: x y z - x y z -
  for (int m = 0; m < 4; ++m)  // (the masked form: the plain one warns in GCC 12)
    two[m] = _mm512_mask_insertf64x4(_mm512_setzero_pd(), 0xff, _mm512_castpd256_pd512(d[2 * m]),
                                     d[2 * m + 1], 1);
  const __m512i xy = _mm512_setr_epi64(0, 4, 8, 12, 1, 5, 9, 13);
  const __m512i zz = _mm512_setr_epi64(2, 6, 10, 14, 2, 6, 10, 14);
  const __m512i low = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11);
  const __m512i high = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  const __m512d xy_low = _mm512_permutex2var_pd(two[0], xy, two[1]);
  const __m512d xy_high = _mm512_permutex2var_pd(two[2], xy, two[3]);
  const __m512d z_low = _mm512_permutex2var_pd(two[0], zz, two[1]);
  const __m512d z_high = _mm512_permutex2var_pd(two[2], zz, two[3]);
  x = _mm512_permutex2var_pd(xy_low, low, xy_high);
  y = _mm512_permutex2var_pd(xy_low, high, xy_high);
  z = _mm512_permutex2var_pd(z_low, low, z_high);
}

// The three doubles at p (the mask keeps the load within the array).
PSY_AVX512 inline __m256d load3(const double* p) { return _mm256_maskz_loadu_pd(7, p); }

// AVX-512, eight pairs at a time: x_j - x_i from 4-wide loads transposed, the states compared
// as bit masks, and the interacting pairs packed into the batch with compress (into a register,
// then a plain store: the slots past the last kept pair are overwritten by the next pairs). The
// same operations in the same order as collect(), so the same bits. The tail (g.count not a
// multiple of 8) and halo groups go to the generic code.
PSY_AVX512 int collect_avx512(
    const PairGroup& g, const double* __restrict x, const double* __restrict r, double touch,
    double near2, unsigned char* __restrict state, Vec3* __restrict history,
    ContactBatch& __restrict b, int c) {
  const int whole = g.halo ? 0 : g.count & ~7;
  const __m512d zero = _mm512_setzero_pd(), near2v = _mm512_set1_pd(near2);
  const __m512d touch2 = _mm512_set1_pd(touch * touch);
  const __m256i end = _mm256_set1_epi32(static_cast<int>(g.second_end));
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m128i touching_bit = _mm_set1_epi8(pair_touching);
  const __m128i interacting_bit = _mm_set1_epi8(pair_interacting);
  for (int t = 0; t < whole; t += 8) {
    const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(g.first + t));
    const __m256i vj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(g.second + t));
    // x_j - x_i of each pair from two masked 4-wide loads (faster than gathers here; the mask
    // keeps the load within the array), then transposed into dx, dy, dz of the 8 pairs.
    __m256d d[8];
    for (int l = 0; l < 8; ++l)
      d[l] = _mm256_sub_pd(load3(x + 3 * std::size_t{g.second[t + l]}),
                           load3(x + 3 * std::size_t{g.first[t + l]}));
    __m512d dx, dy, dz;
    transpose(d, dx, dy, dz);
    const __m512d dist2 = _mm512_add_pd(
        _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    __m512d t2 = touch2;
    if (!(touch > 0.0)) {
      const __m512d sum = _mm512_add_pd(_mm512_mask_i32gather_pd(zero, 0xff, vi, r, 8),
                                         _mm512_mask_i32gather_pd(zero, 0xff, vj, r, 8));
      t2 = _mm512_mul_pd(sum, sum);
    }
    const __mmask8 together = _mm512_cmp_pd_mask(dist2, zero, _CMP_GT_OQ);
    const __mmask8 contact = _mm512_cmp_pd_mask(dist2, t2, _CMP_LT_OQ) & together;
    const __mmask8 near = _mm512_cmp_pd_mask(dist2, near2v, _CMP_LT_OQ) & together;
    const __mmask8 interacting = contact | near;
    const __mmask8 mine = _mm256_cmplt_epu32_mask(vj, end);
    const std::size_t k = g.k0 + t;
    const __m128i old = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(state + k));
    const __mmask8 changed = static_cast<__mmask8>(
        ((_mm_test_epi8_mask(old, touching_bit) ^ contact) |
         (_mm_test_epi8_mask(old, interacting_bit) ^ interacting)) & mine);
    if (changed) [[unlikely]]
      for (int l = 0; l < 8; ++l)
        if (changed >> l & 1)
          set_state(static_cast<unsigned char>((contact >> l & 1 ? pair_touching : 0) |
                                               (interacting >> l & 1 ? pair_interacting : 0)),
                    k + l, state, history);
    const __mmask8 keep = interacting & mine;
    _mm512_storeu_pd(b.dx + c, _mm512_maskz_compress_pd(keep, dx));
    _mm512_storeu_pd(b.dy + c, _mm512_maskz_compress_pd(keep, dy));
    _mm512_storeu_pd(b.dz + c, _mm512_maskz_compress_pd(keep, dz));
    _mm512_storeu_pd(b.gap + c, _mm512_maskz_compress_pd(keep, dist2));
    const __m256i pair = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lanes);
    const __m256i packed_pair = _mm256_maskz_compress_epi32(keep, pair);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.pair + c), packed_pair);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.item + c), packed_pair);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.i + c), _mm256_maskz_compress_epi32(keep, vi));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.j + c), _mm256_maskz_compress_epi32(keep, vj));
    c += _mm_popcnt_u32(keep);
  }
  if (whole == g.count) return c;
  const PairGroup tail{g.first + whole, g.second + whole, g.halo, g.k0 + whole, g.count - whole,
                       g.second_end};
  return collect_pairs_generic(tail, x, r, touch, near2, state, history, b, c);
}

// (__builtin_cpu_init: this initialiser may run before libgcc's own.)
const bool has_avx512 = [] {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
}();

}  // namespace

const char* collect_pairs_path() {
  return has_avx512 ? "its pair test runs the AVX-512 code (the CPU has AVX-512 F, VL, BW, DQ)"
                    : "its pair test runs the generic code (no AVX-512 F, VL, BW, DQ on this CPU)";
}

int collect_pairs(const PairGroup& g, const double* __restrict x, const double* __restrict r,
                  double touch, double near2, unsigned char* __restrict state,
                  Vec3* __restrict history, ContactBatch& __restrict b, int c) {
  return has_avx512 ? collect_avx512(g, x, r, touch, near2, state, history, b, c)
                    : collect_pairs_generic(g, x, r, touch, near2, state, history, b, c);
}

}  // namespace psy::detail
