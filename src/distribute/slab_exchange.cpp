#include "bispec/distribute/slab_exchange.hpp"

#include <omp.h>

#include <climits>
#include <cmath>
#include <string>
#include <utility>

#include "bispec/assign/mas_kernel.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/memory_reuse.hpp"
#include "bispec/core/mpi_datatype.hpp"

namespace bispec {

namespace {

// Base x-plane of a particle, or -1 if its position cannot be located.
inline std::ptrdiff_t base_plane(const double* xyz, double inv_h, std::ptrdiff_t n) {
  std::ptrdiff_t base = 0;
  double offset = 0;
  for (int d = 0; d < 3; ++d)  // the deposit needs every axis finite, not only x
    if (!std::isfinite(xyz[d])) return -1;
  if (!split_grid_coordinate(xyz[0] * inv_h, n, base, offset)) return -1;
  return base;
}

}  // namespace

ParticleSet exchange_to_slab_owners(ParticleSet local, const std::vector<int>& owners, double box,
                                    MPI_Comm comm) {
  int nranks = 1;
  MPI_Comm_size(comm, &nranks);
  const auto n = static_cast<std::ptrdiff_t>(owners.size());
  if (n < 1 || !(box > 0)) throw Error("particle exchange", "needs a mesh and a positive box size");
  for (const int owner : owners)
    if (owner < 0 || owner >= nranks)
      throw Error("particle exchange", "plane owners do not match the communicator");

  const double inv_h = static_cast<double>(n) / box;
  const std::size_t count = local.size();
  const bool has_mass = !local.mass.empty();
  const bool shape_ok = local.pos.size() % 3 == 0 && (!has_mass || local.mass.size() == count);

  // Counting pass, per x-plane: the packing below groups particles by plane, not only by rank, so
  // that each rank receives its particles as a few plane-ordered runs and the deposit sweeps the
  // mesh instead of scattering over it (several times faster once the mesh outgrows the caches).
  // Threads (--threads) take contiguous segments of the particles and count their own planes; the
  // packing below gives each (plane, thread) its own slots in segment order, so the result is the
  // serial one whatever the thread count.
  const int threads = count >= 65536 ? omp_get_max_threads() : 1;
  const auto segment = [&](int t) { return count * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads); };
  std::vector<std::vector<std::size_t>> thread_counts(static_cast<std::size_t>(threads),
                                                      std::vector<std::size_t>(static_cast<std::size_t>(n), 0));
  long long unlocatable = 0;
#pragma omp parallel for num_threads(threads) schedule(static, 1) reduction(+ : unlocatable)
  for (int t = 0; t < threads; ++t) {
    std::vector<std::size_t>& mine = thread_counts[static_cast<std::size_t>(t)];
    for (std::size_t i = segment(t); i < segment(t + 1); ++i) {
      const std::ptrdiff_t plane = base_plane(&local.pos[3 * i], inv_h, n);
      if (plane < 0)
        ++unlocatable;
      else
        ++mine[static_cast<std::size_t>(plane)];
    }
  }
  std::vector<std::size_t> plane_counts(static_cast<std::size_t>(n), 0);
  for (const auto& mine : thread_counts)
    for (std::ptrdiff_t x = 0; x < n; ++x) plane_counts[static_cast<std::size_t>(x)] += mine[static_cast<std::size_t>(x)];
  std::vector<long long> send_counts(static_cast<std::size_t>(nranks), 0);
  for (std::ptrdiff_t x = 0; x < n; ++x)
    send_counts[static_cast<std::size_t>(owners[static_cast<std::size_t>(x)])] +=
        static_cast<long long>(plane_counts[static_cast<std::size_t>(x)]);
  std::vector<long long> recv_counts(static_cast<std::size_t>(nranks), 0);
  MPI_Alltoall(send_counts.data(), 1, MPI_LONG_LONG, recv_counts.data(), 1, MPI_LONG_LONG, comm);
  long long recv_total = 0;
  for (int r = 0; r < nranks; ++r) recv_total += recv_counts[static_cast<std::size_t>(r)];

  // One reduction decides, on every rank alike, whether the exchange can go ahead.
  int flags[4] = {unlocatable > 0 || !shape_ok, has_mass && count > 0, !has_mass && count > 0,
                  static_cast<long long>(count) > INT_MAX || recv_total > INT_MAX};
  int any[4] = {0, 0, 0, 0};
  MPI_Allreduce(flags, any, 4, MPI_INT, MPI_MAX, comm);
  if (any[0])
    throw Error("particle exchange",
                "a particle has a non-finite position (or positions and masses disagree)");
  if (any[1] && any[2]) throw Error("particle exchange", "some ranks hold particle masses and others do not");
  if (any[3])
    throw Error("particle exchange", "too many particles per rank for one MPI exchange; use more ranks");
  const bool send_mass = any[1] != 0;

  std::vector<int> send_n(send_counts.begin(), send_counts.end());
  std::vector<int> recv_n(recv_counts.begin(), recv_counts.end());
  const std::vector<int> send_displs = displacements(send_n);
  const std::vector<int> recv_displs = displacements(recv_n);

  // Packing pass: rank by rank, and within a rank plane by plane.
  std::vector<std::size_t> plane_cursor(static_cast<std::size_t>(n));
  {
    std::vector<std::size_t> rank_cursor(send_displs.begin(), send_displs.end());
    for (std::ptrdiff_t x = 0; x < n; ++x) {
      std::size_t& next = rank_cursor[static_cast<std::size_t>(owners[static_cast<std::size_t>(x)])];
      plane_cursor[static_cast<std::size_t>(x)] = next;
      next += plane_counts[static_cast<std::size_t>(x)];
    }
  }
  // Thread t's first slot in plane x: the plane's first slot plus the earlier threads' counts.
  for (auto& mine : thread_counts)
    for (std::ptrdiff_t x = 0; x < n; ++x) {
      const std::size_t c = mine[static_cast<std::size_t>(x)];
      mine[static_cast<std::size_t>(x)] = plane_cursor[static_cast<std::size_t>(x)];
      plane_cursor[static_cast<std::size_t>(x)] += c;
    }
  std::vector<double> send_pos, send_mass_buffer;
  resize_populated(send_pos, 3 * count);
  resize_populated(send_mass_buffer, send_mass ? count : 0);
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    std::vector<std::size_t>& cursor = thread_counts[static_cast<std::size_t>(t)];
    for (std::size_t i = segment(t); i < segment(t + 1); ++i) {
      const double* xyz = &local.pos[3 * i];
      const std::size_t slot = cursor[static_cast<std::size_t>(base_plane(xyz, inv_h, n))]++;
      send_pos[3 * slot] = xyz[0];
      send_pos[3 * slot + 1] = xyz[1];
      send_pos[3 * slot + 2] = xyz[2];
      if (send_mass) send_mass_buffer[slot] = local.mass[i];
    }
  }
  // The caller's copy is no longer needed as such. Its memory, already faulted in, receives the
  // exchanged particles when it is large enough (fresh pages cost as much as the exchange itself on
  // some machines); otherwise it is freed first. Either way the peak stays near two copies.
  ParticleSet received;
  received.pos = std::move(local.pos);
  received.mass = std::move(local.mass);
  local = ParticleSet();
  if (nranks == 1) {
    received.pos = std::move(send_pos);
    received.mass = std::move(send_mass_buffer);
    return received;
  }
  const auto fit = [](std::vector<double>& v, std::size_t size) {
    if (v.capacity() < size) std::vector<double>().swap(v);
    resize_populated(v, size);
  };
  const ContiguousType triplet(3, MPI_DOUBLE);
  fit(received.pos, 3 * static_cast<std::size_t>(recv_total));
  MPI_Alltoallv(send_pos.data(), send_n.data(), send_displs.data(), triplet.get(), received.pos.data(),
                recv_n.data(), recv_displs.data(), triplet.get(), comm);
  std::vector<double>().swap(send_pos);
  if (send_mass) {
    fit(received.mass, static_cast<std::size_t>(recv_total));
    MPI_Alltoallv(send_mass_buffer.data(), send_n.data(), send_displs.data(), MPI_DOUBLE,
                  received.mass.data(), recv_n.data(), recv_displs.data(), MPI_DOUBLE, comm);
  }
  return received;
}

}  // namespace bispec
