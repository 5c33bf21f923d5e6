// Kernel benchmarks: the triangle-sum kernel (GFLOP/s, 2 flops per field value per triangle:
// a multiply by the hoisted pair product and an add), now and as it was before the register blocking, and one
// shell inverse FFT planned with FFTW_ESTIMATE or FFTW_MEASURE, on one rank (the *Fixed variants
// also under mpirun).
#include <benchmark/benchmark.h>
#include <fftw3.h>
#include <mpi.h>

#include <map>
#include <memory>
#include <random>

#include "bispec/fft/pruned_shell_fft.hpp"
#include "bispec/fft/slab_fft.hpp"
#include "bispec/shells/binning.hpp"
#include "bispec/triangles/triangle_sums.hpp"

namespace bispec_bench {
template <class T>
std::vector<double> reference_triangle_sums(const std::vector<const T*>& a, const std::vector<const T*>& b,
                                            const std::vector<const T*>& c, std::size_t length,
                                            const std::vector<bispec::Triangle>& triangles);
}  // namespace bispec_bench

namespace {

// Random fields of every bispectrum bin of an n^3 grid (the slab of one of `ranks` ranks), and the
// closed triangles, shared by the kernel benchmarks.
template <class T>
struct KernelCase {
  bispec::Binning binning;
  std::vector<bispec::Triangle> triangles;
  std::size_t length = 0;
  std::vector<std::vector<T>> fields;
  std::vector<const T*> pointers;

  KernelCase(int n, int ranks) : binning(bispec::make_binning(n, 1000.0, 3.0, 0.0, 0.0, false)) {
    triangles = bispec::make_triangles(binning, false);
    length = static_cast<std::size_t>(n / ranks) * n * (2 * (n / 2 + 1));
    fields.assign(static_cast<std::size_t>(binning.n_bispec), std::vector<T>(length));
    std::mt19937 rng(1);
    std::normal_distribution<T> normal;
    for (auto& f : fields) {
      for (auto& v : f) v = normal(rng);
      pointers.push_back(f.data());
    }
  }
  void count(benchmark::State& state) const {
    // 2 flops per field value per triangle: a multiply by the hoisted pair product and an add.
    const double flops = 2.0 * static_cast<double>(length) * static_cast<double>(triangles.size());
    state.counters["triangles"] = static_cast<double>(triangles.size());
    state.counters["GFLOP/s"] = benchmark::Counter(flops / 1e9, benchmark::Counter::kIsIterationInvariantRate,
                                                   benchmark::Counter::OneK::kIs1000);
  }
};

// One case at a time (256^3 with 27 shells takes 0.9 GB in float).
template <class T>
const KernelCase<T>& kernel_case(const benchmark::State& state) {
  static std::unique_ptr<KernelCase<T>> held;
  static std::pair<int, int> key;
  const std::pair<int, int> wanted(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  if (!held || key != wanted) {
    held.reset();
    held = std::make_unique<KernelCase<T>>(wanted.first, wanted.second);
    key = wanted;
  }
  return *held;
}

template <class T>
void BM_TriangleSums(benchmark::State& state) {
  const KernelCase<T>& k = kernel_case<T>(state);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        bispec::triangle_sums(k.pointers, k.pointers, k.pointers, k.length, k.triangles));
  k.count(state);
}
// Args: grid n, and the ranks sharing it (256/2: one rank's slab of the 2-rank 256^3 run; 1024/1024:
// one plane of the paper's 1024^3 grid, its 113 shells and 128,269 triangles, for the cache
// behaviour of many fields at once).
BENCHMARK_TEMPLATE(BM_TriangleSums, float)
    ->Args({64, 1})->Args({128, 1})->Args({256, 2})->Args({1024, 1024})->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_TriangleSums, double)->Args({64, 1})->Args({128, 1})->Unit(benchmark::kMillisecond);

// The kernel before the 2-D register blocking, for a before/after ratio measured in one run.
template <class T>
void BM_TriangleSumsReference(benchmark::State& state) {
  const KernelCase<T>& k = kernel_case<T>(state);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        bispec_bench::reference_triangle_sums(k.pointers, k.pointers, k.pointers, k.length, k.triangles));
  k.count(state);
}
BENCHMARK_TEMPLATE(BM_TriangleSumsReference, float)
    ->Args({64, 1})->Args({128, 1})->Args({256, 2})->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_TriangleSumsReference, double)
    ->Args({64, 1})->Args({128, 1})->Unit(benchmark::kMillisecond);

// One shell inverse FFT of an n^3 field in T, planned (inverse only, as for shell fields) with
// FFTW_ESTIMATE (arg 0) or FFTW_MEASURE (arg 1; the planning time is reported as plan_s, outside
// the timed loop).
template <class T>
void BM_ShellInverseFft(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bispec::SlabLayout layout = bispec::make_slab_layout(n, MPI_COMM_WORLD);
  bispec::SlabField<T> field(layout);
  const double t0 = MPI_Wtime();
  const bispec::SlabFft<T> fft(field, MPI_COMM_WORLD, state.range(1) ? FFTW_MEASURE : FFTW_ESTIMATE,
                               bispec::FftDirections::InverseOnly);
  // Google Benchmark calls this function more than once; later plans reuse the in-memory wisdom,
  // so the first planning time is the one reported.
  static std::map<std::pair<int, int>, double> first_plan;
  first_plan.emplace(std::make_pair(n, static_cast<int>(state.range(1))), MPI_Wtime() - t0);
  state.counters["plan_s"] = first_plan.at({n, static_cast<int>(state.range(1))});
  field.fill_zero();
  for (auto _ : state) {
    field.modes()[1] = T(1);
    fft.inverse(field);
    benchmark::ClobberMemory();
  }
}
BENCHMARK_TEMPLATE(BM_ShellInverseFft, float)
    ->Args({128, 0})->Args({128, 1})->Args({256, 0})->Args({256, 1})->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ShellInverseFft, double)
    ->Args({128, 0})->Args({128, 1})->Args({256, 0})->Args({256, 1})->Unit(benchmark::kMillisecond);

// The pruned shell transform (src/fft/pruned_shell_fft.cpp) for a shell of band n/3 (arg 1 = 3:
// the largest shell of the default binning) or n/6 (arg 1 = 6), one non-zero mode; compare with
// BM_ShellInverseFft of the same grid.
template <class T>
void BM_PrunedShellInverseFft(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int band = n / static_cast<int>(state.range(1));
  const bispec::SlabLayout layout = bispec::make_slab_layout(n, MPI_COMM_WORLD);
  bispec::SlabField<T> field(layout);
  const double t0 = MPI_Wtime();
  const bispec::PrunedShellFft<T> fft(layout, MPI_COMM_WORLD, {band});  // planned (measured) here
  state.counters["plan_s"] = MPI_Wtime() - t0;
  for (auto _ : state) {
    field.modes()[1] = T(1);
    fft.inverse(field, band);
    benchmark::ClobberMemory();
  }
}
BENCHMARK_TEMPLATE(BM_PrunedShellInverseFft, float)
    ->Args({128, 3})->Args({128, 6})->Args({256, 3})->Args({256, 6})->Iterations(10)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PrunedShellInverseFft, double)
    ->Args({128, 3})->Args({128, 6})->Args({256, 3})->Args({256, 6})->Iterations(10)->Unit(benchmark::kMillisecond);

// The same under mpirun with several ranks: a fixed iteration count, so that every rank runs the
// collective transform equally often (run with --benchmark_filter=Fixed).
template <class T>
void BM_ShellInverseFftFixed(benchmark::State& state) { BM_ShellInverseFft<T>(state); }
BENCHMARK_TEMPLATE(BM_ShellInverseFftFixed, float)
    ->Args({128, 0})->Args({128, 1})->Args({256, 0})->Args({256, 1})
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ShellInverseFftFixed, double)
    ->Args({128, 0})->Args({128, 1})->Args({256, 0})->Args({256, 1})
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);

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
