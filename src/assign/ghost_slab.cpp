#include "bispec/assign/ghost_slab.hpp"

#include <algorithm>
#include <climits>
#include <string>

#include "bispec/assign/mas_kernel.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/mpi_datatype.hpp"

namespace bispec {

GhostSlab::GhostSlab(SlabField<double>& field, int left, int right, const std::vector<int>& owners,
                     MPI_Comm comm)
    : layout_(field.layout()), owners_(owners), comm_(comm) {
  if (left < 0 || right < 0) throw Error("ghost slab", "ghost widths must not be negative");
  if (static_cast<std::ptrdiff_t>(owners_.size()) != layout_.n)
    throw Error("ghost slab", "plane owners do not match the mesh size");
  if (layout_.local_n0 == 0) return;
  left_ = left;
  right_ = right;
  const auto plane_size = static_cast<std::size_t>(layout_.n * layout_.nz_padded());
  ghosts_.assign(static_cast<std::size_t>(left_ + right_) * plane_size, 0.0);
  planes_.reserve(static_cast<std::size_t>(left_ + layout_.local_n0 + right_));
  for (int g = 0; g < left_; ++g)
    planes_.push_back(ghosts_.data() + static_cast<std::size_t>(g) * plane_size);
  for (std::ptrdiff_t x = 0; x < layout_.local_n0; ++x)
    planes_.push_back(field.real() + layout_.real_index(x, 0, 0));
  for (int g = left_; g < left_ + right_; ++g)
    planes_.push_back(ghosts_.data() + static_cast<std::size_t>(g) * plane_size);
}

GhostSlab::GhostSlab(SlabField<double>& field, MassAssignment mas, const std::vector<int>& owners,
                     MPI_Comm comm)
    : GhostSlab(field, stencil_reach_below(mas), stencil_reach_above(mas), owners, comm) {}

std::ptrdiff_t GhostSlab::ghost_global_plane(int ghost) const {
  const std::ptrdiff_t n = layout_.n;
  const std::ptrdiff_t unwrapped = ghost < left_ ? layout_.local_0_start - left_ + ghost
                                                 : layout_.local_0_start + layout_.local_n0 + (ghost - left_);
  return ((unwrapped % n) + n) % n;
}

void GhostSlab::fold_ghosts() {
  int nranks = 1;
  MPI_Comm_size(comm_, &nranks);
  const std::ptrdiff_t n = layout_.n;
  const auto plane_size = static_cast<std::size_t>(n * layout_.nz_padded());
  // A record is one ghost plane without its z padding, led by its global plane index (exact in a
  // double), so the receiver needs no knowledge of the sender's layout.
  const std::size_t record = 1 + static_cast<std::size_t>(n * n);
  if (record > static_cast<std::size_t>(INT_MAX))
    throw Error("ghost slab", "mesh too large for one MPI record");
  const int ghosts = left_ + right_;

  std::vector<int> send_counts(static_cast<std::size_t>(nranks), 0);
  for (int g = 0; g < ghosts; ++g)
    ++send_counts[static_cast<std::size_t>(owners_[static_cast<std::size_t>(ghost_global_plane(g))])];
  std::vector<int> recv_counts(static_cast<std::size_t>(nranks), 0);
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm_);
  const std::vector<int> send_displs = displacements(send_counts);
  const std::vector<int> recv_displs = displacements(recv_counts);
  const int recv_total = recv_displs.back() + recv_counts.back();

  std::vector<double> send(static_cast<std::size_t>(ghosts) * record);
  {
    std::vector<int> cursor = send_displs;
    for (int g = 0; g < ghosts; ++g) {
      const std::ptrdiff_t global = ghost_global_plane(g);
      const auto slot = static_cast<std::size_t>(
          cursor[static_cast<std::size_t>(owners_[static_cast<std::size_t>(global)])]++);
      double* out = send.data() + slot * record;
      out[0] = static_cast<double>(global);
      const double* in = ghosts_.data() + static_cast<std::size_t>(g) * plane_size;
      for (std::ptrdiff_t y = 0; y < n; ++y) std::copy_n(in + y * layout_.nz_padded(), n, out + 1 + y * n);
    }
  }
  std::vector<double> recv(static_cast<std::size_t>(recv_total) * record);
  const ContiguousType record_type(static_cast<int>(record), MPI_DOUBLE);
  MPI_Alltoallv(send.data(), send_counts.data(), send_displs.data(), record_type.get(), recv.data(),
                recv_counts.data(), recv_displs.data(), record_type.get(), comm_);

  for (int r = 0; r < recv_total; ++r) {
    const double* in = recv.data() + static_cast<std::size_t>(r) * record;
    const auto local_x = static_cast<std::ptrdiff_t>(in[0]) - layout_.local_0_start;
    if (local_x < 0 || local_x >= layout_.local_n0)
      throw Error("ghost slab", "received a plane this rank does not own");
    double* target = planes_[static_cast<std::size_t>(left_ + local_x)];
    for (std::ptrdiff_t y = 0; y < n; ++y) {
      double* row = target + y * layout_.nz_padded();
      const double* src = in + 1 + y * n;
      for (std::ptrdiff_t z = 0; z < n; ++z) row[z] += src[z];
    }
  }
  std::fill(ghosts_.begin(), ghosts_.end(), 0.0);
}

void GhostSlab::fill_ghosts() {
  int nranks = 1;
  MPI_Comm_size(comm_, &nranks);
  const std::ptrdiff_t n = layout_.n;
  const auto plane_size = static_cast<std::size_t>(n * layout_.nz_padded());
  const std::size_t record = static_cast<std::size_t>(n * n);
  if (record > static_cast<std::size_t>(INT_MAX)) throw Error("ghost slab", "mesh too large for one MPI record");
  const int ghosts = left_ + right_;

  // 1. Every rank asks each owner for the planes its ghosts mirror (their global indices).
  std::vector<int> ask_counts(static_cast<std::size_t>(nranks), 0);
  for (int g = 0; g < ghosts; ++g)
    ++ask_counts[static_cast<std::size_t>(owners_[static_cast<std::size_t>(ghost_global_plane(g))])];
  std::vector<int> asked_counts(static_cast<std::size_t>(nranks), 0);
  MPI_Alltoall(ask_counts.data(), 1, MPI_INT, asked_counts.data(), 1, MPI_INT, comm_);
  const std::vector<int> ask_displs = displacements(ask_counts);
  const std::vector<int> asked_displs = displacements(asked_counts);
  const int asked_total = asked_displs.back() + asked_counts.back();
  std::vector<int> ask(static_cast<std::size_t>(ghosts)), ghost_of_slot(static_cast<std::size_t>(ghosts));
  {
    std::vector<int> cursor = ask_displs;
    for (int g = 0; g < ghosts; ++g) {
      const std::ptrdiff_t global = ghost_global_plane(g);
      const int slot = cursor[static_cast<std::size_t>(owners_[static_cast<std::size_t>(global)])]++;
      ask[static_cast<std::size_t>(slot)] = static_cast<int>(global);
      ghost_of_slot[static_cast<std::size_t>(slot)] = g;
    }
  }
  std::vector<int> asked(static_cast<std::size_t>(asked_total));
  MPI_Alltoallv(ask.data(), ask_counts.data(), ask_displs.data(), MPI_INT, asked.data(), asked_counts.data(),
                asked_displs.data(), MPI_INT, comm_);

  // 2. Owners send the planes asked for, without their z padding, in the order asked.
  std::vector<double> send(static_cast<std::size_t>(asked_total) * record);
  for (int r = 0; r < asked_total; ++r) {
    const std::ptrdiff_t local_x = asked[static_cast<std::size_t>(r)] - layout_.local_0_start;
    if (local_x < 0 || local_x >= layout_.local_n0) throw Error("ghost slab", "asked for a plane this rank does not own");
    const double* in = planes_[static_cast<std::size_t>(left_ + local_x)];
    double* out = send.data() + static_cast<std::size_t>(r) * record;
    for (std::ptrdiff_t y = 0; y < n; ++y) std::copy_n(in + y * layout_.nz_padded(), n, out + y * n);
  }
  std::vector<double> recv(static_cast<std::size_t>(ghosts) * record);
  const ContiguousType record_type(static_cast<int>(record), MPI_DOUBLE);
  MPI_Alltoallv(send.data(), asked_counts.data(), asked_displs.data(), record_type.get(), recv.data(),
                ask_counts.data(), ask_displs.data(), record_type.get(), comm_);
  for (int slot = 0; slot < ghosts; ++slot) {
    double* target = ghosts_.data() + static_cast<std::size_t>(ghost_of_slot[static_cast<std::size_t>(slot)]) * plane_size;
    const double* in = recv.data() + static_cast<std::size_t>(slot) * record;
    for (std::ptrdiff_t y = 0; y < n; ++y) std::copy_n(in + y * n, n, target + y * layout_.nz_padded());
  }
}

}  // namespace bispec
