#include "bispec/assign/mass_assignment.hpp"

#include <omp.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "bispec/assign/ghost_slab.hpp"
#include "bispec/assign/mas_kernel.hpp"
#include "bispec/core/error.hpp"

namespace bispec {

namespace {

struct DepositTally {
  double weight = 0;     // sum of the weights deposited here
  double misplaced = 0;  // particles whose stencil misses this rank's planes and ghosts, or unusable
  DepositTally& operator+=(const DepositTally& other) {
    weight += other.weight;
    misplaced += other.misplaced;
    return *this;
  }
};

// The periodic image in [0, n) of a node index in [-n, 2n).
inline std::ptrdiff_t wrap_once(std::ptrdiff_t i, std::ptrdiff_t n) {
  return i < 0 ? i + n : (i >= n ? i - n : i);
}

// The deposit loop over particles [begin, end), with the MAS order a compile-time constant so the
// stencil loops unroll.
template <int P, class Real>
DepositTally deposit(const BasicParticleSet<Real>& particles, double inv_h, double shift, GhostSlab& slab,
                     std::size_t begin, std::size_t end) {
  const SlabLayout& layout = slab.layout();
  const std::ptrdiff_t n = layout.n;
  const std::ptrdiff_t stride = slab.row_stride();
  const std::ptrdiff_t extended = slab.extended_planes();
  const std::ptrdiff_t first_extended = slab.left() - layout.local_0_start;  // extended index of base plane 0
  const bool has_mass = !particles.mass.empty();
  const Real* pos = particles.pos.data();

  DepositTally tally;
  for (std::size_t i = begin; i < end; ++i) {
    // Each axis: base node (wrapped) plus a stencil evaluated at the in-cell offset, so the node
    // offsets stay small and wrapping needs one comparison.
    std::ptrdiff_t base[3];
    double offset[3];
    if (!split_grid_coordinate(static_cast<double>(pos[3 * i]) * inv_h, n, base[0], offset[0]) ||
        !split_grid_coordinate(static_cast<double>(pos[3 * i + 1]) * inv_h, n, base[1], offset[1]) ||
        !split_grid_coordinate(static_cast<double>(pos[3 * i + 2]) * inv_h, n, base[2], offset[2])) {
      tally.misplaced += 1;
      continue;
    }
    double wx[4], wy[4], wz[4];
    std::ptrdiff_t fx = 0, fy = 0, fz = 0;
    mas_stencil_order<P>(offset[0] + shift, fx, wx);
    mas_stencil_order<P>(offset[1] + shift, fy, wy);
    mas_stencil_order<P>(offset[2] + shift, fz, wz);
    const std::ptrdiff_t ex = base[0] + first_extended + fx;
    if (ex < 0 || ex + P > extended) {
      tally.misplaced += 1;
      continue;
    }
    std::ptrdiff_t row[4], col[4];
    for (int k = 0; k < P; ++k) {
      row[k] = wrap_once(base[1] + fy + k, n) * stride;
      col[k] = wrap_once(base[2] + fz + k, n);
    }
    const double m = has_mass ? particles.mass[i] : 1.0;
    tally.weight += m;
    const std::ptrdiff_t z0 = base[2] + fz;
    const bool z_contiguous = z0 >= 0 && z0 + P <= n;  // all but the stencils crossing z = 0
    for (int a = 0; a < P; ++a) {
      double* plane = slab.plane(ex + a);
      const double wa = m * wx[a];
      for (int b = 0; b < P; ++b) {
        double* line = plane + row[b];
        const double wab = wa * wy[b];
        if (z_contiguous)
          for (int c = 0; c < P; ++c) line[z0 + c] += wab * wz[c];
        else
          for (int c = 0; c < P; ++c) line[col[c]] += wab * wz[c];
      }
    }
  }
  return tally;
}

// Threads (docs/conventions.md: Performance options --threads) split this rank's planes into chunks of consecutive base planes,
// wide enough (P + 2 planes) that the stencils of chunks two apart never meet: the even chunks are
// deposited in parallel, then the odd ones, so no two threads add to one node at once. The exchange
// delivers the particles as a few runs sorted by base plane (one per source rank), so each chunk is
// a few index ranges found by bisection; other input is deposited serially. Within a chunk the
// particles keep their order, so a given thread count always gives the same mesh.
template <int P, class Real>
DepositTally deposit_parallel(const BasicParticleSet<Real>& particles, double inv_h, double shift, GhostSlab& slab) {
  const SlabLayout& layout = slab.layout();
  const std::size_t count = particles.size();
  const int threads = omp_get_max_threads();
  const std::ptrdiff_t chunks = std::min<std::ptrdiff_t>(2 * threads, layout.local_n0 / (P + 2)) / 2 * 2;
  const auto serial = [&] { return deposit<P>(particles, inv_h, shift, slab, 0, count); };
  if (threads < 2 || chunks < 2) return serial();
  const Real* pos = particles.pos.data();
  // This rank's plane of particle i, or -1 if it has none (then the serial deposit reports it).
  const auto plane = [&](std::size_t i) {
    std::ptrdiff_t base = 0;
    double offset = 0;
    if (!split_grid_coordinate(static_cast<double>(pos[3 * i]) * inv_h, layout.n, base, offset))
      return std::ptrdiff_t(-1);
    const std::ptrdiff_t local = base - layout.local_0_start;
    return local >= 0 && local < layout.local_n0 ? local : std::ptrdiff_t(-1);
  };
  // Where the planes step down: the starts of the sorted runs. Each thread scans one segment,
  // carrying the previous particle's plane.
  std::vector<std::size_t> run_start = {0};
  bool usable = true;
#pragma omp parallel for schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    const std::size_t begin = count * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
    const std::size_t end = count * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads);
    std::vector<std::size_t> mine;
    bool ok = true;
    std::ptrdiff_t previous = begin > 0 ? plane(begin - 1) : 0;
    for (std::size_t i = begin; i < end; ++i) {
      const std::ptrdiff_t p = plane(i);
      if (p < 0) ok = false;
      else if (p < previous) mine.push_back(i);
      previous = p;
    }
#pragma omp critical
    {
      run_start.insert(run_start.end(), mine.begin(), mine.end());
      usable = usable && ok;
    }
  }
  if (!usable || run_start.size() > 64) return serial();
  std::sort(run_start.begin(), run_start.end());
  run_start.push_back(count);
  const std::ptrdiff_t width = (layout.local_n0 + chunks - 1) / chunks;
  // ranges[c]: chunk c's index ranges, one per run.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> ranges(static_cast<std::size_t>(chunks));
  for (std::size_t r = 0; r + 1 < run_start.size(); ++r) {
    std::size_t lo = run_start[r];
    for (std::ptrdiff_t c = 0; c < chunks; ++c) {
      // First particle of the run at or beyond chunk c + 1's first plane.
      std::size_t a = lo, b = run_start[r + 1];
      while (a < b) {
        const std::size_t mid = a + (b - a) / 2;
        if (plane(mid) < (c + 1) * width) a = mid + 1;
        else b = mid;
      }
      if (a > lo) ranges[static_cast<std::size_t>(c)].emplace_back(lo, a);
      lo = a;
    }
  }
  std::vector<DepositTally> tallies(static_cast<std::size_t>(chunks));
  for (std::ptrdiff_t parity = 0; parity < 2; ++parity) {
#pragma omp parallel for schedule(dynamic, 1)
    for (std::ptrdiff_t c = parity; c < chunks; c += 2)
      for (const auto& [begin, end] : ranges[static_cast<std::size_t>(c)])
        tallies[static_cast<std::size_t>(c)] += deposit<P>(particles, inv_h, shift, slab, begin, end);
  }
  DepositTally total;
  for (const DepositTally& t : tallies) total += t;
  return total;
}

}  // namespace

MeshDeposit::MeshDeposit(SlabField<double>& field, double box, MassAssignment mas, double shift_cells,
                         const std::vector<int>& owners, MPI_Comm comm)
    : layout_(field.layout()), mas_(mas), shift_(shift_cells), comm_(comm) {
  // Checks on values every rank shares, so every rank throws alike.
  if (layout_.n < 4) throw Error("mass assignment", "the mesh needs at least 4 points per side");
  if (!(box > 0)) throw Error("mass assignment", "the box size must be positive");
  if (!(shift_cells >= 0 && shift_cells <= 0.5))
    throw Error("mass assignment", "the shift must lie in [0, 1/2] cells");
  inv_h_ = static_cast<double>(layout_.n) / box;
  field.fill_zero();
  slab_ = std::make_unique<GhostSlab>(field, mas, owners, comm);
}

MeshDeposit::~MeshDeposit() = default;
MeshDeposit::MeshDeposit(MeshDeposit&&) noexcept = default;

template <class Real>
void MeshDeposit::add(const BasicParticleSet<Real>& particles) {
  const bool shape_ok =
      particles.pos.size() % 3 == 0 && (particles.mass.empty() || particles.mass.size() == particles.size());
  if (!shape_ok) {
    misplaced_ += 1;
    return;
  }
  if (layout_.local_n0 == 0) {
    misplaced_ += static_cast<double>(particles.size());
    return;
  }
  DepositTally tally;
  switch (mas_) {
    case MassAssignment::NGP:
      tally += deposit_parallel<1>(particles, inv_h_, shift_, *slab_);
      break;
    case MassAssignment::CIC:
      tally += deposit_parallel<2>(particles, inv_h_, shift_, *slab_);
      break;
    case MassAssignment::TSC:
      tally += deposit_parallel<3>(particles, inv_h_, shift_, *slab_);
      break;
    case MassAssignment::PCS:
      tally += deposit_parallel<4>(particles, inv_h_, shift_, *slab_);
      break;
  }
  weight_ += tally.weight;
  misplaced_ += tally.misplaced;
}
template void MeshDeposit::add(const BasicParticleSet<float>&);
template void MeshDeposit::add(const BasicParticleSet<double>&);

double MeshDeposit::finish() {
  double sums[2] = {weight_, misplaced_};
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm_);
  if (sums[1] > 0)
    throw Error("mass assignment",
                std::to_string(static_cast<long long>(sums[1])) +
                    " particle(s) could not be deposited: not on the rank owning their base plane, a "
                    "non-finite position, or masses not matching positions");
  slab_->fold_ghosts();
  return sums[0];
}

double assign_mass(const ParticleSet& particles, double box, MassAssignment mas, double shift_cells,
                   SlabField<double>& field, const std::vector<int>& owners, MPI_Comm comm) {
  MeshDeposit deposit(field, box, mas, shift_cells, owners, comm);
  deposit.add(particles);
  return deposit.finish();
}

void to_density_contrast(SlabField<double>& field, double total_weight) {
  const SlabLayout& layout = field.layout();
  if (!(total_weight > 0))
    throw Error("mass assignment", "no mass was deposited: the density contrast is undefined");
  const double n = static_cast<double>(layout.n);
  const double inv_mean = n * n * n / total_weight;
  double* data = field.real();
  for (std::ptrdiff_t x = 0; x < layout.local_n0; ++x)
    for (std::ptrdiff_t y = 0; y < layout.n; ++y) {
      double* row = data + layout.real_index(x, y, 0);
      for (std::ptrdiff_t z = 0; z < layout.n; ++z) row[z] = row[z] * inv_mean - 1;
    }
}

}  // namespace bispec
