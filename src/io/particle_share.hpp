#pragma once
// What every parallel particle reader does the same way once it knows where the particles are:
// split them into contiguous rank shares, wrap coordinates into the box (SPEC §2) and turn
// per-particle masses into the shot-noise weight n_effective (SPEC §5).
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bispec/io/gadget_hdf5_reader.hpp"
#include "broadcast_buffer.hpp"

namespace bispec::detail {

// First particle of rank `rank`'s share when `n` particles are split over `size` ranks: shares
// are contiguous and differ by at most one particle.
std::uint64_t share_begin(std::uint64_t n, int rank, int size);

// `x` (Mpc/h, finite) taken into [0, box); sets `wrapped` when it was outside.
double wrap_periodic(double x, double box, bool& wrapped);

// Equal masses known from the mass table alone: every selected (type, piece) with particles has
// the same non-zero table entry. counts[i] and table_masses[i] describe one (type, piece).
bool uniform_table_mass(const std::vector<std::uint64_t>& counts, const std::vector<double>& table_masses);

// The snapshot metadata every reader sends from the root to all ranks, in one fixed order.
void pack_snapshot_info(const SnapshotInfo& info, BroadcastBuffer& buffer);
SnapshotInfo unpack_snapshot_info(BroadcastBuffer& buffer);

// "0, 1, 4": a type selection for messages.
std::string type_list(const std::vector<int>& ptypes);

// Collective. Sums the wrap counts into info.n_wrapped and sets info.n_effective = (Σm)^2 / Σm^2
// (n_total when `per_particle_mass` is false). Masses that turn out all equal are dropped, so the
// pipeline takes its equal-weight path. Throws the same Error(path, ...) on every rank if the total
// mass is zero.
void finish_particle_input(ParticleInput& input, bool per_particle_mass, std::uint64_t local_wrapped,
                           const std::string& path, MPI_Comm comm);

}  // namespace bispec::detail
