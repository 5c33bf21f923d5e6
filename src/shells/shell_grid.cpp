#include "bispec/shells/shell_grid.hpp"

#include <cmath>
#include <complex>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/mpi_datatype.hpp"

namespace bispec {

bool fft_friendly(long n) {
  if (n < 1) return false;
  for (const long p : {2L, 3L, 5L, 7L})
    while (n % p == 0) n /= p;
  return n == 1;
}

int shell_grid_size(int ngrid, double kmax_f) {
  // docs/conventions.md: Shells: M > 3 kmax/k_f (the 1e-9 absorbs the rounding of an edge meant to
  // make 3 kmax/k_f an integer; M = 3 kmax/k_f would still be exact, modes lying strictly below kmax).
  long m = static_cast<long>(std::floor(3.0 * kmax_f + 1e-9)) + 1;
  while (!fft_friendly(m)) ++m;
  return m < ngrid ? static_cast<int>(m) : ngrid;
}

int shell_grid_size(const Binning& binning, ShellGridChoice choice, double kmax) {
  // The default kmax keeps the mesh (docs/conventions.md: Shells): its last edge lies just below
  // N k_f/3, where a grid a few percent smaller would save little and change every default run's
  // grid, FFT plans and cached counts.
  const bool below_default = kmax > 0 && kmax / binning.kf() < binning.ngrid / 3.0 - 1e-9;
  if (choice == ShellGridChoice::Full || !below_default) return binning.ngrid;
  return shell_grid_size(binning.ngrid, binning.hi(binning.n_bispec - 1));
}

Binning on_shell_grid(const Binning& binning, int m) {
  Binning b = binning;
  b.ngrid = m;
  return b;
}

namespace {

// The signed components |s| < reach, ascending, and where each sits along an axis of n points.
std::vector<std::ptrdiff_t> components_below(double reach) {
  std::vector<std::ptrdiff_t> s;
  const auto c = static_cast<std::ptrdiff_t>(std::ceil(reach));
  for (std::ptrdiff_t v = -c; v <= c; ++v)
    if (std::abs(static_cast<double>(v)) < reach) s.push_back(v);
  return s;
}

std::ptrdiff_t index_on(std::ptrdiff_t s, std::ptrdiff_t n) { return s < 0 ? s + n : s; }

}  // namespace

SlabField<double> copy_modes_to_grid(const SlabField<double>& full, const SlabLayout& to, double reach,
                                     MPI_Comm comm) {
  const SlabLayout& from = full.layout();
  const std::ptrdiff_t n = from.n, m = to.n;
  if (m > n || 3.0 * reach > static_cast<double>(m) + 1e-9)
    throw Error("shell grid", "cannot hold the modes below " + std::to_string(reach) + " k_f of a " +
                                  std::to_string(n) + "^3 mesh on " + std::to_string(m) + "^3");
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const std::vector<int> owner_n = plane_owners(from, comm), owner_m = plane_owners(to, comm);
  const std::vector<std::ptrdiff_t> sx = components_below(reach);
  // kz runs over the half spectrum: 0 <= kz < reach.
  std::ptrdiff_t kz_count = 0;
  while (static_cast<double>(kz_count) < reach) ++kz_count;
  const auto owner_from = [&](std::ptrdiff_t s) { return owner_n[static_cast<std::size_t>(index_on(s, n))]; };
  const auto owner_to = [&](std::ptrdiff_t s) { return owner_m[static_cast<std::size_t>(index_on(s, m))]; };

  // One element is a row (x, y) of kz_count modes; every rank lists the rows in the same order (x,
  // then y, ascending), so a receiver knows each row's place from the sender alone.
  const auto per_rank = static_cast<std::size_t>(ranks);
  std::vector<int> send_n(per_rank, 0), recv_n(per_rank, 0);
  const auto ny = static_cast<int>(sx.size());
  for (const std::ptrdiff_t x : sx) {
    if (owner_from(x) == rank) send_n[static_cast<std::size_t>(owner_to(x))] += ny;
    if (owner_to(x) == rank) recv_n[static_cast<std::size_t>(owner_from(x))] += ny;
  }
  const std::vector<int> send_at = displacements(send_n), recv_at = displacements(recv_n);
  const std::size_t row = static_cast<std::size_t>(kz_count);
  std::optional<SlabField<double>> out;
  std::vector<std::complex<double>> send, receive;
  // Allocation may fail on one rank only: every rank learns it before the all-to-all.
  collective_try(comm, [&] {
    out.emplace(to);
    send.resize(row * static_cast<std::size_t>(send_at.back() + send_n.back()));
    receive.resize(row * static_cast<std::size_t>(recv_at.back() + recv_n.back()));
  });
  const std::complex<double>* modes = full.modes();
  for (int d = 0; d < ranks; ++d) {
    std::complex<double>* at =
        send.data() + row * static_cast<std::size_t>(send_at[static_cast<std::size_t>(d)]);
    for (const std::ptrdiff_t x : sx) {
      if (owner_from(x) != rank || owner_to(x) != d) continue;
      for (const std::ptrdiff_t y : sx) {
        std::memcpy(at, modes + from.complex_index(index_on(x, n) - from.local_0_start, index_on(y, n), 0),
                    sizeof(std::complex<double>) * row);
        at += row;
      }
    }
  }
  const ContiguousType element(2 * static_cast<int>(kz_count), MPI_DOUBLE);
  MPI_Alltoallv(send.data(), send_n.data(), send_at.data(), element.get(), receive.data(), recv_n.data(),
                recv_at.data(), element.get(), comm);
  std::complex<double>* into = out->modes();
  for (int s = 0; s < ranks; ++s) {
    const std::complex<double>* at =
        receive.data() + row * static_cast<std::size_t>(recv_at[static_cast<std::size_t>(s)]);
    for (const std::ptrdiff_t x : sx) {
      if (owner_from(x) != s || owner_to(x) != rank) continue;
      for (const std::ptrdiff_t y : sx) {
        std::memcpy(into + to.complex_index(index_on(x, m) - to.local_0_start, index_on(y, m), 0), at,
                    sizeof(std::complex<double>) * row);
        at += row;
      }
    }
  }
  return std::move(*out);
}

}  // namespace bispec
