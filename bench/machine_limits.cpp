// The machine's own limits, against which the kernel and the rank scaling are judged:
// the float multiply-add peak of one core, and the memory bandwidth of a STREAM-like triad. Run
// under `mpirun -np 1` and `-np 2` (--benchmark_filter=Machine): each rank prints its own rate, so
// the sum over ranks against the one-rank figure is the most any memory-bound stage can gain from
// a second rank on this node.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace {

// Independent multiply-add chains, more than the FMA latency x throughput, so the units never wait.
constexpr int kChains = 12;
constexpr long kSteps = 1 << 22;

void BM_MachineFmaPeakFloat(benchmark::State& state) {
  for (auto _ : state) {
#if defined(__AVX512F__)
    constexpr int lanes = 16;
    __m512 acc[kChains];
    for (int c = 0; c < kChains; ++c) acc[c] = _mm512_set1_ps(1.0f + 1e-7f * static_cast<float>(c));
    const __m512 scale = _mm512_set1_ps(0.9999999f), shift = _mm512_set1_ps(1e-7f);
    for (long s = 0; s < kSteps; ++s)
      for (int c = 0; c < kChains; ++c) acc[c] = _mm512_fmadd_ps(acc[c], scale, shift);
    float total = 0;
    for (int c = 0; c < kChains; ++c) {
      alignas(64) float out[lanes];
      _mm512_store_ps(out, acc[c]);
      for (const float v : out) total += v;
    }
#else
    constexpr int lanes = 8;  // what the compiler makes of it; a lower bound without AVX-512
    float acc[kChains][lanes];
    for (int c = 0; c < kChains; ++c)
      for (int l = 0; l < lanes; ++l) acc[c][l] = 1.0f + 1e-7f * static_cast<float>(c);
    for (long s = 0; s < kSteps; ++s)
      for (int c = 0; c < kChains; ++c)
#pragma omp simd
        for (int l = 0; l < lanes; ++l) acc[c][l] = acc[c][l] * 0.9999999f + 1e-7f;
    float total = 0;
    for (int c = 0; c < kChains; ++c)
      for (int l = 0; l < lanes; ++l) total += acc[c][l];
#endif
    benchmark::DoNotOptimize(total);
    state.counters["GFLOP"] = benchmark::Counter(2.0 * lanes * kChains * static_cast<double>(kSteps) / 1e9,
                                                   benchmark::Counter::kIsIterationInvariantRate,
                                                   benchmark::Counter::OneK::kIs1000);
  }
}
BENCHMARK(BM_MachineFmaPeakFloat)->Iterations(20)->Unit(benchmark::kMillisecond);

// z = x + s y over three 64 Mi-float arrays (768 MB, far beyond the caches); the rate counts the
// three arrays once, as STREAM does.
void BM_MachineTriadFloat(benchmark::State& state) {
  const std::size_t n = std::size_t{64} << 20;
  std::vector<float> x(n, 1.0f), y(n, 2.0f), z(n, 0.0f);
  for (auto _ : state) {
    const float* xs = x.data();
    const float* ys = y.data();
    float* zs = z.data();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) zs[i] = xs[i] + 1.0001f * ys[i];
    benchmark::ClobberMemory();
    x.swap(z);
  }
  state.counters["GB"] = benchmark::Counter(3.0 * sizeof(float) * static_cast<double>(n) / 1e9,
                                              benchmark::Counter::kIsIterationInvariantRate,
                                              benchmark::Counter::OneK::kIs1000);
}
BENCHMARK(BM_MachineTriadFloat)->Iterations(20)->Unit(benchmark::kMillisecond);

}  // namespace
