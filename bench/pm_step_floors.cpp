// Floors for the PM force's particle passes (docs/performance.md: The PM step against its floors):
// a plain CIC interpolation of one and of three precomputed mesh fields, and a plain CIC deposit,
// at the particle count and slab of one rank of `bispec evolve`'s 128^3 particles on the 256^3 mesh
// with 2 ranks (128 planes of 256 x 258 doubles plus 2 + 4 ghost planes, 128^3 / 2 particles), against
// the real force (PmForce::compute) on the same particles. Arg 0: the particles as `evolve` has them,
// a lattice of spacing 2 cells displaced by up to 1 cell and ordered by x plane (as the exchange
// leaves them), lattice order within a plane; arg 1: the same positions in random order.
//
// Run under mpirun with the ranks of the run it stands for (each rank times its own slab, so the
// cores share memory bandwidth as in the run); the iteration counts are fixed, so the collective
// BM_PmForce runs equally often on every rank; threads per rank as `bispec evolve` has them. Only rank 0 reports. Counters: ns_per_particle (wall)
// and cpu_ns_per_particle (the thread's CPU time, steadier on a shared machine), and
// for BM_PmForce the force's parts per particle (deposit_ns, interpolation_ns) or per call.
#include <benchmark/benchmark.h>
#include <mpi.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "bispec/core/threads.hpp"
#include "bispec/distribute/slab_exchange.hpp"
#include "bispec/evolve/pm_force.hpp"
#include "bispec/fft/slab_fft.hpp"

namespace {

constexpr int kMesh = 256;      // PM mesh per side
constexpr int kLattice = 128;   // particles per side (lattice spacing 2 cells)
constexpr int kBelow = 2;       // ghost planes below the owned ones (as the fused force reads)
constexpr int kAbove = 4;       // and above

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int world_size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

// This rank's particles (H = 1: positions in cells, box = kMesh) and its slab of planes.
struct FloorCase {
  std::ptrdiff_t planes = 0, first_plane = 0;  // owned planes and the first one's global index
  std::ptrdiff_t stride = kMesh + 2;           // padded row, as the real-to-complex layout has it
  std::ptrdiff_t plane_size = kMesh * (kMesh + 2);
  std::vector<double> pos;                     // x y z, global cells
  std::vector<double> mesh[3];                 // (kBelow + planes + kAbove) planes each

  FloorCase(bool random_order) {
    const int ranks = world_size(), rank = world_rank();
    planes = kMesh / ranks;
    first_plane = planes * rank;
    const int lattice_planes = kLattice / ranks;
    std::mt19937_64 rng(1 + static_cast<unsigned>(rank));
    std::uniform_real_distribution<double> shift(-1.0, 1.0);
    const auto wrap = [](double u) { return u < 0 ? u + kMesh : (u >= kMesh ? u - kMesh : u); };
    for (int ix = 0; ix < lattice_planes; ++ix)
      for (int iy = 0; iy < kLattice; ++iy)
        for (int iz = 0; iz < kLattice; ++iz) {
          // x stays within the rank's planes (2 ix + 1 ± 1), y and z wrap.
          pos.push_back(static_cast<double>(first_plane) + 2.0 * ix + 1 + 0.999 * shift(rng));
          pos.push_back(wrap(2.0 * iy + 1 + shift(rng)));
          pos.push_back(wrap(2.0 * iz + 1 + shift(rng)));
        }
    const std::size_t count = pos.size() / 3;
    std::vector<std::size_t> order(count);
    std::iota(order.begin(), order.end(), 0);
    if (random_order)
      std::shuffle(order.begin(), order.end(), rng);
    else  // by x plane, lattice order within a plane: the exchange's counting sort
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return std::floor(pos[3 * a]) < std::floor(pos[3 * b]);
      });
    std::vector<double> sorted(pos.size());
    for (std::size_t i = 0; i < count; ++i)
      for (int d = 0; d < 3; ++d) sorted[3 * i + d] = pos[3 * order[i] + d];
    pos.swap(sorted);
    std::normal_distribution<double> normal;
    for (auto& m : mesh) {
      m.resize(static_cast<std::size_t>((kBelow + planes + kAbove) * plane_size));
      for (double& v : m) v = normal(rng);
    }
  }
  std::size_t count() const { return pos.size() / 3; }
  // Nanoseconds per particle per iteration, wall and this thread's CPU (steadier on a shared
  // machine), from seconds timed around the benchmark's loop.
  void report(benchmark::State& state, double wall, double cpu) const {
    const double per = 1e9 / static_cast<double>(state.iterations()) / static_cast<double>(count());
    state.counters["ns_per_particle"] = wall * per;
    state.counters["cpu_ns_per_particle"] = cpu * per;
  }
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

const FloorCase& floor_case(const benchmark::State& state) {
  static std::unique_ptr<FloorCase> held[2];
  const int order = static_cast<int>(state.range(0));
  if (!held[order]) held[order] = std::make_unique<FloorCase>(order == 1);
  return *held[order];
}

// One axis: the lower node (wrapped in y and z, unwrapped in x) and the two CIC weights, no shift.
struct Axis {
  std::ptrdiff_t lo, hi;
  double w_lo, w_hi;
};
inline Axis axis(double u, bool wrap) {
  const double f = std::floor(u);
  Axis a;
  a.lo = static_cast<std::ptrdiff_t>(f);
  a.w_hi = u - f;
  a.w_lo = 1 - a.w_hi;
  a.hi = wrap && a.lo + 1 == kMesh ? 0 : a.lo + 1;
  return a;
}

// Plain CIC interpolation of `fields` precomputed fields (1 or 3) to every particle.
template <int Fields>
void interpolate(const FloorCase& k, std::vector<double>& out) {
  const double* pos = k.pos.data();
  const std::size_t count = k.count();
  for (std::size_t i = 0; i < count; ++i) {
    const Axis ax = axis(pos[3 * i] - static_cast<double>(k.first_plane), false), ay = axis(pos[3 * i + 1], true),
               az = axis(pos[3 * i + 2], true);
    const std::ptrdiff_t p0 = (ax.lo + kBelow) * k.plane_size, p1 = p0 + k.plane_size;
    const std::ptrdiff_t r0 = ay.lo * k.stride, r1 = ay.hi * k.stride;
    for (int d = 0; d < Fields; ++d) {
      const double* m = k.mesh[d].data();
      const double lo = ay.w_lo * (az.w_lo * m[p0 + r0 + az.lo] + az.w_hi * m[p0 + r0 + az.hi]) +
                        ay.w_hi * (az.w_lo * m[p0 + r1 + az.lo] + az.w_hi * m[p0 + r1 + az.hi]);
      const double hi = ay.w_lo * (az.w_lo * m[p1 + r0 + az.lo] + az.w_hi * m[p1 + r0 + az.hi]) +
                        ay.w_hi * (az.w_lo * m[p1 + r1 + az.lo] + az.w_hi * m[p1 + r1 + az.hi]);
      out[3 * i + static_cast<std::size_t>(d)] = ax.w_lo * lo + ax.w_hi * hi;
    }
  }
}

template <int Fields>
void BM_CicInterpolate(benchmark::State& state) {
  const FloorCase& k = floor_case(state);
  std::vector<double> out(3 * k.count());
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = MPI_Wtime(), c0 = thread_cpu_seconds();
  for (auto _ : state) {
    interpolate<Fields>(k, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  k.report(state, MPI_Wtime() - t0, thread_cpu_seconds() - c0);
}
BENCHMARK_TEMPLATE(BM_CicInterpolate, 1)->Arg(0)->Arg(1)->Iterations(20)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_CicInterpolate, 3)->Arg(0)->Arg(1)->Iterations(20)->Unit(benchmark::kMillisecond);

// Plain CIC deposit of unit masses into one mesh (the deposit's particle loop alone: the mesh is
// not zeroed, the ghosts not folded).
void BM_CicDeposit(benchmark::State& state) {
  FloorCase& k = const_cast<FloorCase&>(floor_case(state));
  double* m = k.mesh[0].data();
  const double* pos = k.pos.data();
  const std::size_t count = k.count();
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = MPI_Wtime(), c0 = thread_cpu_seconds();
  for (auto _ : state) {
    for (std::size_t i = 0; i < count; ++i) {
      const Axis ax = axis(pos[3 * i] - static_cast<double>(k.first_plane), false), ay = axis(pos[3 * i + 1], true),
                 az = axis(pos[3 * i + 2], true);
      const std::ptrdiff_t p0 = (ax.lo + kBelow) * k.plane_size, p1 = p0 + k.plane_size;
      const std::ptrdiff_t r0 = ay.lo * k.stride, r1 = ay.hi * k.stride;
      const double w0 = ax.w_lo, w1 = ax.w_hi;
      m[p0 + r0 + az.lo] += w0 * ay.w_lo * az.w_lo;
      m[p0 + r0 + az.hi] += w0 * ay.w_lo * az.w_hi;
      m[p0 + r1 + az.lo] += w0 * ay.w_hi * az.w_lo;
      m[p0 + r1 + az.hi] += w0 * ay.w_hi * az.w_hi;
      m[p1 + r0 + az.lo] += w1 * ay.w_lo * az.w_lo;
      m[p1 + r0 + az.hi] += w1 * ay.w_lo * az.w_hi;
      m[p1 + r1 + az.lo] += w1 * ay.w_hi * az.w_lo;
      m[p1 + r1 + az.hi] += w1 * ay.w_hi * az.w_hi;
    }
    benchmark::ClobberMemory();
  }
  k.report(state, MPI_Wtime() - t0, thread_cpu_seconds() - c0);
}
BENCHMARK(BM_CicDeposit)->Arg(0)->Arg(1)->Iterations(20)->Unit(benchmark::kMillisecond);

// The deposit's two passes over the mesh: zeroing it, and δ = ρ c − 1 (to_density_contrast), at the
// memory's speed; ns_per_particle divides by the same particle count for comparison.
void BM_MeshZeroAndContrast(benchmark::State& state) {
  FloorCase& k = const_cast<FloorCase&>(floor_case(state));
  double* m = k.mesh[1].data();
  const std::size_t size = k.mesh[1].size();
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = MPI_Wtime(), c0 = thread_cpu_seconds();
  for (auto _ : state) {
    std::fill(m, m + size, 0.0);
    benchmark::ClobberMemory();
    for (std::size_t j = 0; j < size; ++j) m[j] = m[j] * 0.5 - 1;
    benchmark::ClobberMemory();
  }
  k.report(state, MPI_Wtime() - t0, thread_cpu_seconds() - c0);
}
BENCHMARK(BM_MeshZeroAndContrast)->Arg(0)->Iterations(20)->Unit(benchmark::kMillisecond);

// The real force (PmForce, `bispec evolve`'s kernel) on the same particles; its parts per particle.
void BM_PmForce(benchmark::State& state) {
  const FloorCase& k = floor_case(state);
  bispec::ParticleSet p;
  p.pos = k.pos;
  p.vel.assign(p.pos.size(), 0.0);
  bispec::PmForce force(kMesh, kMesh, 0.3, MPI_COMM_WORLD, bispec::PmKernel{});
  p = bispec::exchange_to_slab_owners(std::move(p), force.owners(), kMesh, MPI_COMM_WORLD);
  if (state.range(0) == 1) {  // the exchange sorted them by plane: shuffle them again
    std::mt19937_64 rng(7);
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<double> shuffled(p.pos.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int d = 0; d < 3; ++d) shuffled[3 * i + d] = p.pos[3 * order[i] + d];
    p.pos.swap(shuffled);
  }
  std::vector<double> acc;
  force.compute(p, acc);  // warm: the first call faults in the meshes
  const bispec::PmForceTimes before = force.times();
  MPI_Barrier(MPI_COMM_WORLD);
  for (auto _ : state) force.compute(p, acc);
  const bispec::PmForceTimes& after = force.times();
  const double calls = static_cast<double>(state.iterations()), per = 1e9 / calls / static_cast<double>(p.size());
  state.counters["deposit_ns"] = (after.deposit - before.deposit) * per;
  state.counters["interpolation_ns"] = (after.interpolation - before.interpolation) * per;
  state.counters["ghosts_ms"] = (after.ghosts - before.ghosts) * 1e3 / calls;
  state.counters["ffts_ms"] = (after.forward_fft + after.inverse_fft - before.forward_fft - before.inverse_fft) * 1e3 / calls;
  state.counters["potential_ms"] = (after.potential - before.potential) * 1e3 / calls;
  state.counters["ns_per_particle"] = (after.total() - before.total()) * per;
}
BENCHMARK(BM_PmForce)->Arg(0)->Arg(1)->Iterations(10)->Unit(benchmark::kMillisecond);

// The other ranks run the same benchmarks (the force is collective) and print nothing.
class QuietReporter : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>&) override {}
};

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  {
    bispec::FftwMpiSession fftw;
    // Threads per rank as `bispec evolve` resolves them (1 each for 2 ranks on 2 cores).
    const bispec::ScopedThreads threads(bispec::resolve_threads(0, MPI_COMM_WORLD));
    benchmark::Initialize(&argc, argv);
    if (world_rank() == 0) {
      benchmark::RunSpecifiedBenchmarks();
    } else {
      QuietReporter quiet;
      benchmark::RunSpecifiedBenchmarks(&quiet);
    }
    benchmark::Shutdown();
  }
  MPI_Finalize();
  return 0;
}
