// Kernel benchmarks: the triangle-sum kernel (GFLOP/s, 2 flops per field value per triangle:
// a multiply by the hoisted pair product and an add) and one shell inverse FFT, on one rank.
#include <benchmark/benchmark.h>
#include <fftw3.h>
#include <mpi.h>

#include <random>

#include "bispec/fft/slab_fft.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/triangles/triangle_sums.hpp"

namespace {

void BM_TriangleSums(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bispec::Binning binning = bispec::make_binning(n, 1000.0, 3.0, 0.0, 0.0, false);
  const auto triangles = bispec::make_triangles(binning, false);
  const std::size_t length = static_cast<std::size_t>(n) * n * (2 * (n / 2 + 1));
  std::vector<std::vector<float>> fields(static_cast<std::size_t>(binning.n_bispec), std::vector<float>(length));
  std::mt19937 rng(1);
  std::normal_distribution<float> normal;
  std::vector<const float*> pointers;
  for (auto& f : fields) {
    for (auto& v : f) v = normal(rng);
    pointers.push_back(f.data());
  }
  for (auto _ : state) benchmark::DoNotOptimize(bispec::triangle_sums(pointers, pointers, pointers, length, triangles));
  const double flops = 2.0 * static_cast<double>(length) * static_cast<double>(triangles.size());
  state.counters["triangles"] = static_cast<double>(triangles.size());
  state.counters["GFLOP/s"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate,
                                                 benchmark::Counter::OneK::kIs1000);
  state.counters["GFLOP/s"].value /= 1e9;
}
BENCHMARK(BM_TriangleSums)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

void BM_ShellInverseFft(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bispec::SlabLayout layout = bispec::make_slab_layout(n, MPI_COMM_WORLD);
  bispec::SlabField<float> field(layout);
  const bispec::SlabFft<float> fft(field, MPI_COMM_WORLD, FFTW_ESTIMATE);
  for (auto _ : state) {
    field.modes()[1] = 1.0f;
    fft.inverse(field);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ShellInverseFft)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  {
    bispec::FftwMpiSession fftw;
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  }
  MPI_Finalize();
  return 0;
}
