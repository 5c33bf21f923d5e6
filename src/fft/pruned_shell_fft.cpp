#include "bispec/fft/pruned_shell_fft.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <string>
#include <type_traits>

#include "bispec/core/error.hpp"
#include "bispec/core/memory_reuse.hpp"
#include "bispec/core/mpi_datatype.hpp"
#include "bispec/fft/fft_wisdom.hpp"
#include "fftw_api.hpp"

namespace bispec {

namespace {
template <class T>
using Fftw1d = detail::FftwApi<T>;

template <class T>
using Plan = typename Fftw1d<T>::plan;

template <class T>
FftwPlan<T> checked(Plan<T> p) {
  if (!p) throw Error("fft", "FFTW could not plan a pruned shell transform");
  return FftwPlan<T>(p);
}
}  // namespace

int shell_band(double hi, std::ptrdiff_t n) {
  const auto band = static_cast<std::ptrdiff_t>(std::ceil(hi));
  return static_cast<int>(std::clamp<std::ptrdiff_t>(band, 1, n / 2 + 1));
}

// Per band: the non-zero rows (global x, the same set serves y) and the 1-D plans.
template <class T>
struct PrunedShellFft<T>::Plans {
  std::vector<std::ptrdiff_t> rows;                         // |signed mode| < band, increasing
  std::vector<std::ptrdiff_t> rows_of;                      // how many of them each rank's slab holds
  std::ptrdiff_t zc = 0;                                     // kz < zc
  std::vector<std::pair<std::ptrdiff_t, FftwPlan<T>>> along_y;  // (first local x-plane, plan) per run
  FftwPlan<T> along_x;  // in place: on the field (one rank) or on work_ (several)
};
static_assert(!std::is_copy_constructible_v<FftwPlan<double>> && std::is_nothrow_move_constructible_v<FftwPlan<double>>,
              "a plan has one owner");

template <class T>
PrunedShellFft<T>::Buffer::~Buffer() {
  Fftw1d<T>::free(data);
}

template <class T>
void PrunedShellFft<T>::Buffer::reserve(std::size_t count) {
  if (count <= size) return;
  Fftw1d<T>::free(data);
  data = Fftw1d<T>::alloc_complex(count);
  size = data ? count : 0;
  if (!data) throw std::bad_alloc();
  populate_pages(data, sizeof(std::complex<T>) * count);  // fresh pages mapped in one call (memory_reuse.hpp)
}

template <class T>
PrunedShellFft<T>::PrunedShellFft(const SlabLayout& layout, MPI_Comm comm, const std::vector<int>& bands,
                                  const FftPlanning& planning, std::ptrdiff_t chunk_rows)
    : layout_(layout), comm_(comm), chunk_rows_(std::min(std::max<std::ptrdiff_t>(chunk_rows, 0), rows())) {
  static_assert(!std::is_copy_constructible_v<Plans>, "the plans of a band have one owner");
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &ranks_);
  owner_ = plane_owners(layout, comm);
  slab_start_.assign(static_cast<std::size_t>(ranks_), 0);
  slab_count_.assign(static_cast<std::size_t>(ranks_), 0);
  for (std::ptrdiff_t x = layout.n - 1; x >= 0; --x) {
    const auto r = static_cast<std::size_t>(owner_[static_cast<std::size_t>(x)]);
    ++slab_count_[r];
    slab_start_[r] = x;
  }
  int widest = 1;
  for (const int band : bands) widest = std::max(widest, planned_band(band));
  const std::ptrdiff_t zc = std::min<std::ptrdiff_t>(widest, layout.nz_complex());
  if (ranks_ > 1)
    for (Buffer* b : {&work_, &receive_}) b->reserve(static_cast<std::size_t>(layout.n * layout.local_n0 * zc));
  // Measured on scratch memory (measuring overwrites it), with the wisdom of the cache folder.
  const unsigned flags = layout.n >= planning.measure_from ? FFTW_MEASURE : FFTW_ESTIMATE;
  const unsigned c2r_flags = layout.n >= planning.measure_c2r_from ? FFTW_MEASURE : FFTW_ESTIMATE;
  SlabField<T> scratch(layout);
  with_fft_wisdom<T>(planning, comm, [&] {
    for (const int band : bands) plan_band(band, scratch.modes(), flags);
    const auto along_z = [&](std::ptrdiff_t rows) {
      return checked<T>(Fftw1d<T>::rows_c2r(static_cast<int>(layout.n), static_cast<int>(rows), scratch.modes(),
                                            c2r_flags));
    };
    if (layout.local_n0 > 0) c2r_plan_ = along_z(rows());
    if (chunk_rows_ > 0) {
      chunk_plan_ = along_z(chunk_rows_);
      if (rows() % chunk_rows_ > 0) last_chunk_plan_ = along_z(rows() % chunk_rows_);
    }
  });
}

// Defined here, where Plans is complete.
template <class T>
PrunedShellFft<T>::~PrunedShellFft() = default;

template <class T>
int PrunedShellFft<T>::planned_band(int band) const {
  // Rounded up to a multiple of n/32: at most about 11 different bands to plan up to kmax = N/3
  // (measuring costs ~0.2 s per band at 256^3), at the price of a few more zero pencils.
  const int step = static_cast<int>(std::max<std::ptrdiff_t>(1, layout_.n / 32));
  return std::clamp((std::max(band, 1) + step - 1) / step * step, 1, static_cast<int>(layout_.n / 2 + 1));
}

template <class T>
void PrunedShellFft<T>::plan_band(int band, std::complex<T>* a, unsigned flags) {
  band = planned_band(band);
  if (plans_.count(band)) return;
  using iodim = typename Fftw1d<T>::iodim;
  const std::ptrdiff_t n = layout_.n, nzc = layout_.nz_complex(), nxl = layout_.local_n0;
  auto plans = std::make_unique<Plans>();
  plans->zc = std::min<std::ptrdiff_t>(band, nzc);
  plans->rows_of.assign(static_cast<std::size_t>(ranks_), 0);
  for (std::ptrdiff_t x = 0; x < n; ++x)
    if (std::abs(signed_mode(x, n)) < band) {
      plans->rows.push_back(x);
      ++plans->rows_of[static_cast<std::size_t>(owner_[static_cast<std::size_t>(x)])];
    }
  // Pass 1: along y (stride nzc) for kz < zc, on each run of consecutive local planes in `rows`.
  for (std::size_t r = 0; r < plans->rows.size();) {
    std::size_t e = r;
    while (e + 1 < plans->rows.size() && plans->rows[e + 1] == plans->rows[e] + 1) ++e;
    const std::ptrdiff_t lo = std::max(plans->rows[r], layout_.local_0_start);
    const std::ptrdiff_t hi = std::min(plans->rows[e] + 1, layout_.local_0_start + nxl);
    if (hi > lo) {
      const iodim dims[1] = {{n, nzc, nzc}};
      const iodim many[2] = {{hi - lo, n * nzc, n * nzc}, {plans->zc, 1, 1}};
      const std::ptrdiff_t first = lo - layout_.local_0_start;
      plans->along_y.emplace_back(first, checked<T>(Fftw1d<T>::guru_backward(1, dims, 2, many, a + first * n * nzc, flags)));
    }
    r = e + 1;
  }
  // Pass 2: along x.
  if (ranks_ == 1) {
    const iodim dims[1] = {{n, n * nzc, n * nzc}};
    const iodim many[2] = {{n, nzc, nzc}, {plans->zc, 1, 1}};
    plans->along_x = checked<T>(Fftw1d<T>::guru_backward(1, dims, 2, many, a, flags));
  } else if (nxl > 0) {
    // In place on work_, [x][local y][kz < zc].
    const iodim dims[1] = {{n, nxl * plans->zc, nxl * plans->zc}};
    const iodim many[2] = {{nxl, plans->zc, plans->zc}, {plans->zc, 1, 1}};
    plans->along_x = checked<T>(Fftw1d<T>::guru_backward(1, dims, 2, many, work_.data, flags));
  }
  plans_.emplace(band, std::move(plans));
}

template <class T>
const typename PrunedShellFft<T>::Plans& PrunedShellFft<T>::plans_of(int band) const {
  const auto found = plans_.find(planned_band(band));
  if (found == plans_.end()) throw Error("fft", "pruned shell transform used for a band it was not planned for");
  return *found->second;
}

template <class T>
void PrunedShellFft<T>::first_passes(SlabField<T>& field, const Plans& p, std::complex<T>* rows) const {
  double fftw_start = MPI_Wtime();
  const auto fftw_done = [&] { timing_.fftw_seconds += MPI_Wtime() - fftw_start; };
  const std::ptrdiff_t n = layout_.n, nzc = layout_.nz_complex(), nxl = layout_.local_n0, zc = p.zc;
  const std::ptrdiff_t x_start = layout_.local_0_start;
  const std::size_t run = sizeof(std::complex<T>) * static_cast<std::size_t>(zc);
  std::complex<T>* a = field.modes();
  for (const auto& [first, plan] : p.along_y) Fftw1d<T>::exec(plan.get(), a + first * n * nzc);
  fftw_done();

  if (ranks_ == 1) {
    fftw_start = MPI_Wtime();
    Fftw1d<T>::exec(p.along_x.get(), a);
    fftw_done();
    return;
  }
  const ContiguousType element(2, Fftw1d<T>::mpi());
  const auto ranks = static_cast<std::size_t>(ranks_), me = static_cast<std::size_t>(rank_);
  const auto owner = [&](std::ptrdiff_t x) { return static_cast<std::size_t>(owner_[static_cast<std::size_t>(x)]); };
  const std::vector<std::ptrdiff_t>& rows_of = p.rows_of;
  if (static_cast<std::size_t>(n * nxl * zc) > std::min(work_.size, receive_.size))
    throw Error("fft", "pruned shell transform buffers too small for kz below " + std::to_string(zc));
  std::complex<T>* receive = receive_.data;
  std::complex<T>* work = work_.data;
  const std::size_t row = static_cast<std::size_t>(nxl * zc);  // one x of `rows`: [local y][kz < zc]

  // The all-to-all: this slab's rows x in `rows` to the y-slabs, as [x][y of the receiver][kz < zc],
  // sent from work_. This rank's own block keeps its place in the displacements but is copied
  // directly, not sent.
  std::vector<int> send_n(ranks), recv_n(ranks);
  for (std::size_t d = 0; d < ranks; ++d) {
    send_n[d] = static_cast<int>(rows_of[me] * slab_count_[d] * zc);
    recv_n[d] = static_cast<int>(rows_of[d] * nxl * zc);
  }
  std::vector<int> send_at = displacements(send_n), recv_at = displacements(recv_n);
  for (std::size_t d = 0; d < ranks; ++d) {
    if (d == me) continue;
    std::complex<T>* out = work + send_at[d];
    for (const std::ptrdiff_t x : p.rows)
      if (owner(x) == me)
        for (std::ptrdiff_t y = slab_start_[d]; y < slab_start_[d] + slab_count_[d]; ++y, out += zc)
          std::memcpy(out, a + ((x - x_start) * n + y) * nzc, run);
  }
  send_n[me] = recv_n[me] = 0;
  MPI_Alltoallv(work, send_n.data(), send_at.data(), element.get(), receive, recv_n.data(), recv_at.data(),
                element.get(), comm_);
  if (nxl == 0) return;
  // rows = [x][local y][kz < zc]: received rows, this rank's own rows, zero elsewhere.
  std::vector<const std::complex<T>*> next(ranks);
  for (std::size_t s = 0; s < ranks; ++s) next[s] = receive + recv_at[s];
  std::vector<bool> filled(static_cast<std::size_t>(n), false);
  for (const std::ptrdiff_t x : p.rows) {
    const std::size_t source = owner(x);
    std::complex<T>* out = rows + static_cast<std::size_t>(x) * row;
    filled[static_cast<std::size_t>(x)] = true;
    if (source == me) {
      for (std::ptrdiff_t yl = 0; yl < nxl; ++yl)
        std::memcpy(out + yl * zc, a + ((x - x_start) * n + x_start + yl) * nzc, run);
    } else {
      std::memcpy(out, next[source], sizeof(std::complex<T>) * row);
      next[source] += row;
    }
  }
  for (std::ptrdiff_t x = 0; x < n; ++x)
    if (!filled[static_cast<std::size_t>(x)]) std::fill_n(rows + static_cast<std::size_t>(x) * row, row, std::complex<T>(0));
  fftw_start = MPI_Wtime();
  Fftw1d<T>::exec(p.along_x.get(), rows);
  fftw_done();
}

template <class T>
void PrunedShellFft<T>::inverse(SlabField<T>& field, int band) const {
  const double start = MPI_Wtime();
  const Plans& p = plans_of(band);
  first_passes(field, p, work_.data);
  if (ranks_ > 1) {
    // Into the field, whose modes have all been sent or copied: row x * nxl + yl is the pencil
    // (x, y_start + yl). Its kz >= zc were zero and stay so. No all-to-all back to the x-slabs:
    // the consumers sum products of fields in one layout (output_layout()).
    const std::ptrdiff_t nzc = layout_.nz_complex(), zc = p.zc;
    std::complex<T>* a = field.modes();
    for (std::ptrdiff_t r = 0; r < rows(); ++r)
      std::memcpy(a + r * nzc, work_.data + r * zc, sizeof(std::complex<T>) * static_cast<std::size_t>(zc));
  }
  const double fftw_start = MPI_Wtime();
  if (c2r_plan_) Fftw1d<T>::exec_c2r(c2r_plan_.get(), field.modes());
  timing_.fftw_seconds += MPI_Wtime() - fftw_start;
  timing_.transform_seconds += MPI_Wtime() - start;
  ++timing_.transforms;
}

template <class T>
void PrunedShellFft<T>::spectrum(SlabField<T>& field, int band, Spectrum& out) const {
  const double start = MPI_Wtime();
  const Plans& p = plans_of(band);
  const std::ptrdiff_t nzc = layout_.nz_complex(), zc = p.zc;
  const std::size_t run = sizeof(std::complex<T>) * static_cast<std::size_t>(zc);
  out.zc = zc;
  out.values.reserve(static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, rows() * zc)));
  first_passes(field, p, out.values.data);
  std::complex<T>* a = field.modes();
  if (ranks_ == 1)  // the x pass left the rows in the field
    for (std::ptrdiff_t r = 0; r < rows(); ++r) std::memcpy(out.values.data + r * zc, a + r * nzc, run);
  timing_.transform_seconds += MPI_Wtime() - start;
  ++timing_.transforms;
  // The y pass wrote kz < zc of every y on the local planes of the band (and, with one rank, the x
  // pass every plane): zero them again, nothing else was written.
  const std::ptrdiff_t n = layout_.n;
  const auto clear_plane = [&](std::ptrdiff_t local_x) {
    for (std::ptrdiff_t y = 0; y < n; ++y) std::memset(static_cast<void*>(a + (local_x * n + y) * nzc), 0, run);
  };
  if (ranks_ == 1) {
    for (std::ptrdiff_t x = 0; x < layout_.local_n0; ++x) clear_plane(x);
  } else {
    for (const std::ptrdiff_t x : p.rows)
      if (x >= layout_.local_0_start && x < layout_.local_0_start + layout_.local_n0)
        clear_plane(x - layout_.local_0_start);
  }
}

template <class T>
void PrunedShellFft<T>::to_real(const Spectrum& s, std::ptrdiff_t first, std::ptrdiff_t count, T* out) const {
  const double start = MPI_Wtime();
  if (chunk_rows_ <= 0 || first < 0 || first % chunk_rows_ != 0 || first + count > rows() ||
      (count != chunk_rows_ && !(count == rows() % chunk_rows_ && first + count == rows())))
    throw Error("fft", "pruned shell transform: rows " + std::to_string(first) + " + " + std::to_string(count) +
                           " are not one of its chunks");
  const std::ptrdiff_t n = layout_.n, nzc = layout_.nz_complex(), zc = s.zc;
  auto* rows = reinterpret_cast<std::complex<T>*>(out);
  for (std::ptrdiff_t r = 0; r < count; ++r) {
    std::complex<T>* row = rows + r * nzc;
    std::memcpy(static_cast<void*>(row), s.values.data + (first + r) * zc,
                sizeof(std::complex<T>) * static_cast<std::size_t>(zc));
    std::fill(row + zc, row + nzc, std::complex<T>(0));
  }
  const double fftw_start = MPI_Wtime();
  Fftw1d<T>::exec_c2r((count == chunk_rows_ ? chunk_plan_ : last_chunk_plan_).get(), rows);
  timing_.fftw_seconds += MPI_Wtime() - fftw_start;
  for (std::ptrdiff_t r = 0; r < count; ++r) std::fill(out + r * 2 * nzc + n, out + (r + 1) * 2 * nzc, T(0));
  timing_.transform_seconds += MPI_Wtime() - start;
}

template class PrunedShellFft<float>;
template class PrunedShellFft<double>;

}  // namespace bispec
