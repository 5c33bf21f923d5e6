#pragma once
// The triangle sums' register-tiled kernel (internal to src/triangles). Included by
// triangle_sums.cpp, compiled for the build's target, and by tile_kernel_avx512.cpp, compiled for
// AVX-512 and picked at run time on CPUs that have it (docs/building.md: CPU). Everything here has
// internal linkage and uses no out-of-line library templates, so that no AVX-512 copy of a shared
// function can be linked into the portable code.
#include <array>
#include <cstddef>
#include <utility>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace bispec {

namespace {
// Elements per partial sum in registers: 16 terms per SIMD lane, as before the 2-D blocking, so
// the float rounding stays at the level of the fields' own. The chunks' lanes are then added in T
// over the block (a second, short level: at most kBlock / kChunk terms) and the lanes in double.
constexpr std::size_t kChunk = 256;
// Register tile: kPairs pairs (i, j) with the same j times up to kThirds third fields l, i.e.
// kPairs + 1 + kThirds loads feed kPairs * kThirds multiply-adds (24 accumulators of the 32 AVX-512
// registers). The pair products are formed in registers, not stored: storing them cost a third of
// the multiply-adds' time.
constexpr int kPairs = 4;
constexpr int kThirds = 6;

// One SIMD register of T and the few operations the kernel needs. Every triangle's sum goes
// through the same operations in the same order whichever tile it sits in, so a triangle's result
// does not depend on the other triangles in the list (shell groups rely on that).
#if defined(__AVX512F__)
// The 8 lanes' sum in a fixed order. (The masked forms with a zero source avoid GCC 12's
// -Wuninitialized false alarms in the unmasked intrinsics.)
inline double sum_lanes(__m512d v) {
  const __m256d a =
      _mm256_add_pd(_mm512_maskz_extractf64x4_pd(0xF, v, 0), _mm512_maskz_extractf64x4_pd(0xF, v, 1));
  const __m128d b = _mm_add_pd(_mm256_castpd256_pd128(a), _mm256_extractf128_pd(a, 1));
  return _mm_cvtsd_f64(_mm_add_sd(b, _mm_unpackhi_pd(b, b)));
}

// GCC otherwise folds the loads into every multiply-add's memory operand, loading each product
// and third P or M times instead of once: an empty asm that "modifies" the register forbids that.
template <class R>
inline void keep_in_register(R& r) {
#if defined(__GNUC__)
  __asm__("" : "+v"(r));
#else
  (void)r;
#endif
}

template <class T>
struct Simd;
template <>
struct Simd<float> {
  using reg = __m512;
  static constexpr int width = 16;
  static reg zero() { return _mm512_setzero_ps(); }
  static reg load(const float* p) { return _mm512_loadu_ps(p); }
  static reg load_first(const float* p, int n) {
    return _mm512_maskz_loadu_ps(static_cast<__mmask16>((1u << n) - 1u), p);
  }
  static reg mul(reg a, reg b) { return _mm512_mul_ps(a, b); }
  static reg fma(reg a, reg b, reg acc) { return _mm512_fmadd_ps(a, b, acc); }
  static reg add(reg a, reg b) { return _mm512_add_ps(a, b); }
  static void pin(reg& r) { keep_in_register(r); }
  static double sum(reg r) {
    const __m512d bits = _mm512_castps_pd(r);
    const auto half = [](__m512d whole, int upper) {
      return _mm256_castpd_ps(upper ? _mm512_maskz_extractf64x4_pd(0xF, whole, 1)
                                    : _mm512_maskz_extractf64x4_pd(0xF, whole, 0));
    };
    const __m512d lo = _mm512_maskz_cvtps_pd(0xFF, half(bits, 0));
    const __m512d hi = _mm512_maskz_cvtps_pd(0xFF, half(bits, 1));
    return sum_lanes(_mm512_add_pd(lo, hi));
  }
};
template <>
struct Simd<double> {
  using reg = __m512d;
  static constexpr int width = 8;
  static reg zero() { return _mm512_setzero_pd(); }
  static reg load(const double* p) { return _mm512_loadu_pd(p); }
  static reg load_first(const double* p, int n) {
    return _mm512_maskz_loadu_pd(static_cast<__mmask8>((1u << n) - 1u), p);
  }
  static reg mul(reg a, reg b) { return _mm512_mul_pd(a, b); }
  static reg fma(reg a, reg b, reg acc) { return _mm512_fmadd_pd(a, b, acc); }
  static reg add(reg a, reg b) { return _mm512_add_pd(a, b); }
  static void pin(reg& r) { keep_in_register(r); }
  static double sum(reg r) { return sum_lanes(r); }
};
#else
// Portable fallback: 64 bytes of lanes as plain arrays (the compiler vectorises what it can).
template <class T>
struct Simd {
  static constexpr int width = static_cast<int>(64 / sizeof(T));
  struct reg {
    T v[width];
  };
  static reg zero() { return reg{}; }
  static reg load(const T* p) {
    reg r;
    for (int w = 0; w < width; ++w) r.v[w] = p[w];
    return r;
  }
  static reg load_first(const T* p, int n) {
    reg r{};
    for (int w = 0; w < n; ++w) r.v[w] = p[w];
    return r;
  }
  static reg mul(reg a, const reg& b) {
#pragma omp simd
    for (int w = 0; w < width; ++w) a.v[w] *= b.v[w];
    return a;
  }
  // A multiply and an add (fused only where the compiler contracts them, the same way everywhere).
  static reg fma(const reg& a, const reg& b, reg acc) {
#pragma omp simd
    for (int w = 0; w < width; ++w) acc.v[w] += a.v[w] * b.v[w];
    return acc;
  }
  static reg add(reg a, const reg& b) {
#pragma omp simd
    for (int w = 0; w < width; ++w) a.v[w] += b.v[w];
    return a;
  }
  static void pin(reg&) {}
  static double sum(const reg& r) {
    double s = 0;
    for (int w = 0; w < width; ++w) s += static_cast<double>(r.v[w]);
    return s;
  }
};
#endif

// out[p * stride + m] = Σ_x (a_p[x] b[x]) third_m[x] over `count` elements, for P fields a_p that
// share the second field b, and M thirds. The pair product is rounded to T before the multiply-add,
// as a stored product would be, so the result does not depend on P or M.
template <class T, int P, int M>
void tile_kernel(const T* const* a, const T* b, const T* const* third, std::size_t count, double* out,
                 std::size_t stride) {
  using S = Simd<T>;
  using R = typename S::reg;
  constexpr std::size_t W = S::width;
  R level2[P][M];
  for (int p = 0; p < P; ++p)
    for (int m = 0; m < M; ++m) level2[p][m] = S::zero();
  for (std::size_t chunk = 0; chunk < count; chunk += kChunk) {
    const std::size_t end = count < chunk + kChunk ? count : chunk + kChunk;
    R acc[P][M];
    for (int p = 0; p < P; ++p)
      for (int m = 0; m < M; ++m) acc[p][m] = S::zero();
    // (The main and the masked step are written out twice: through a lambda GCC keeps the
    // accumulators in memory.)
    std::size_t x = chunk;
    for (; x + W <= end; x += W) {
      const R bv = S::load(b + x);
      R pv[P];
      for (int p = 0; p < P; ++p) {
        pv[p] = S::mul(S::load(a[p] + x), bv);
        S::pin(pv[p]);
      }
      for (int m = 0; m < M; ++m) {
        R cv = S::load(third[m] + x);
        S::pin(cv);
        for (int p = 0; p < P; ++p) acc[p][m] = S::fma(pv[p], cv, acc[p][m]);
      }
    }
    if (x < end) {  // a slab whose length is not a multiple of the SIMD width
      const int left = static_cast<int>(end - x);
      const R bv = S::load_first(b + x, left);
      R pv[P];
      for (int p = 0; p < P; ++p) pv[p] = S::mul(S::load_first(a[p] + x, left), bv);
      for (int m = 0; m < M; ++m) {
        const R cv = S::load_first(third[m] + x, left);
        for (int p = 0; p < P; ++p) acc[p][m] = S::fma(pv[p], cv, acc[p][m]);
      }
    }
    for (int p = 0; p < P; ++p)
      for (int m = 0; m < M; ++m) level2[p][m] = S::add(level2[p][m], acc[p][m]);
  }
  for (int p = 0; p < P; ++p)
    for (int m = 0; m < M; ++m) out[static_cast<std::size_t>(p) * stride + m] = S::sum(level2[p][m]);
}

template <class T>
using Kernel = void (*)(const T* const*, const T*, const T* const*, std::size_t, double*, std::size_t);

template <class T, int P, std::size_t... M>
constexpr std::array<Kernel<T>, kThirds> kernel_row(std::index_sequence<M...>) {
  return {&tile_kernel<T, P, static_cast<int>(M) + 1>...};
}

template <class T>
using KernelTable = std::array<std::array<Kernel<T>, kThirds>, kPairs>;

// kernels<T>()[P - 1][M - 1] sums P products against M thirds, compiled for this translation unit's
// instruction set.
template <class T>
const KernelTable<T>& kernels() {
  static const KernelTable<T> table = {
      kernel_row<T, 1>(std::make_index_sequence<kThirds>()),
      kernel_row<T, 2>(std::make_index_sequence<kThirds>()),
      kernel_row<T, 3>(std::make_index_sequence<kThirds>()),
      kernel_row<T, 4>(std::make_index_sequence<kThirds>())};
  return table;
}

}  // namespace

namespace detail {
// The kernels of tile_kernel_avx512.cpp (defined only when BISPEC_TILE_KERNEL_AVX512 is).
const KernelTable<float>& avx512_kernels(float);
const KernelTable<double>& avx512_kernels(double);
}  // namespace detail

}  // namespace bispec
