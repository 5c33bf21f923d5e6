#pragma once
// The inverse FFT of a band-limited shell field that skips the pencils known to be zero (see
// docs/performance.md). A shell holds modes with |n| < hi only, so every component |n_c| < band,
// band = ceil(hi). The 3-D c2r transform is done as three passes of 1-D transforms:
//   1. along y, on this rank's x-planes with |nx| < band and for kz < band only;
//   2. along x for kz < band: in place with one rank; with several, the (x, kz < band) rows go to
//      y-slabs by an all-to-all and are transformed there, into the field's storage;
//   3. c2r along z over every (x, y) row of this rank.
// The values are SlabFft::inverse's (unnormalised, docs/conventions.md: Units and Fourier convention) to round-off. With one rank they are in
// its padded slab layout; with several each rank keeps its y-slab of every x (output_layout(), a
// PencilLayout), which saves the all-to-all back to x-slabs: the triangle sums only need all fields
// in one layout.
// The 1-D plans are measured (FFTW_ESTIMATE plans the strided passes up to 6x slower) on scratch
// memory when the transform is made, with the wisdom kept like the other shell transforms'.
#include <mpi.h>

#include <array>
#include <complex>
#include <map>
#include <memory>
#include <vector>

#include "bispec/fft/fft_wisdom.hpp"
#include "bispec/fft/fftw_plan.hpp"
#include "bispec/fft/pencil_layout.hpp"
#include "bispec/grid/slab_field.hpp"

namespace bispec {

template <class T>
class PrunedShellFft {
 public:
  // Collective: plans the transforms of every band in `bands` (each in [1, n/2+1]; larger means no
  // pruning) as `planning` says (measured or estimated, wisdom folder, threads). The y-slabs of the
  // middle pass follow the x-slabs' distribution of `layout`. With chunk_rows > 0 the last pass is
  // also planned on chunks of that many rows, for to_real().
  PrunedShellFft(const SlabLayout& layout, MPI_Comm comm, const std::vector<int>& bands,
                 const FftPlanning& planning = FftPlanning(), std::ptrdiff_t chunk_rows = 0);
  ~PrunedShellFft();
  PrunedShellFft(const PrunedShellFft&) = delete;
  PrunedShellFft& operator=(const PrunedShellFft&) = delete;

  // Collective, in place: `field` holds modes with |n_x|, |n_y|, n_z < band only, band one of those
  // planned. On return it holds Σ_k F_k e^{+ik·x}: padded real rows (the z padding unspecified),
  // row r the values at the (x, y) of pencil_of_row(r), z = 0..n-1.
  void inverse(SlabField<T>& field, int band) const;

  // FFTW-aligned storage: plans made on one buffer run on another only at the same alignment.
  struct Buffer {
    std::complex<T>* data = nullptr;
    std::size_t size = 0;
    Buffer() = default;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;
    Buffer(Buffer&& other) noexcept : data(other.data), size(other.size) { other.data = nullptr, other.size = 0; }
    Buffer& operator=(Buffer&&) = delete;
    ~Buffer();
    void reserve(std::size_t count);  // at least `count` values; the contents are lost when it grows
  };

  // A shell transformed but for the last pass: every output row (output_layout()'s order) with its
  // kz < zc modes, rows() x zc values. Much smaller than the real field (zc ≈ band, not n/2 + 1),
  // so a shell is kept so and made real a chunk of rows at a time (to_real).
  struct Spectrum {
    Buffer values;
    std::ptrdiff_t zc = 0;
  };

  // Collective: the y and x passes of inverse() into `out`. `field` holds modes as for inverse();
  // afterwards it is zero wherever the transform wrote, so a field that started all zero can take
  // the next shell's modes.
  void spectrum(SlabField<T>& field, int band, Spectrum& out) const;
  // Local: the last pass (c2r along z) of rows [first, first + count) of `s`, into count padded
  // real rows at `out` (FFTW-aligned, count * nz_padded values, the z padding zeroed): inverse()'s
  // rows. `count` is chunk_rows(), or the rows left after the last whole chunk.
  void to_real(const Spectrum& s, std::ptrdiff_t first, std::ptrdiff_t count, T* out) const;
  std::ptrdiff_t chunk_rows() const { return chunk_rows_; }
  std::ptrdiff_t rows() const { return layout_.local_n0 * layout_.n; }

  // Where inverse() leaves the rows: x-slabs with one rank, y-slabs with several (this rank's
  // y-slab, which has as many planes as its x-slab, of every x).
  PencilLayout output_layout() const {
    return ranks_ == 1 ? PencilLayout::x_slabs(layout_) : PencilLayout::y_slabs(layout_);
  }
  // The global (x, y) whose values inverse() leaves in local row r: output_layout()'s.
  std::array<std::ptrdiff_t, 2> pencil_of_row(std::ptrdiff_t row) const {
    return output_layout().pencil_of_row(row);
  }

  // This rank's time in the transforms so far (MPI_Wtime around the calls): the whole of every
  // inverse(), spectrum() and to_real() (their copies and all-to-all included, not the zeroing of
  // spectrum()'s input), and the part spent in FFTW's executes; `transforms` counts inverse() and
  // spectrum().
  struct Timing {
    double transform_seconds = 0, fftw_seconds = 0;
    int transforms = 0;
  };
  const Timing& timing() const { return timing_; }

 private:
  struct Plans;
  int planned_band(int band) const;
  const Plans& plans_of(int band) const;
  // Passes 1 and 2. With one rank in place on `field`; with several the x pass's rows
  // [x][local y][kz < zc] end in `rows` (n * local_n0 * zc values, FFTW-aligned).
  void first_passes(SlabField<T>& field, const Plans& p, std::complex<T>* rows) const;
  void plan_band(int band, std::complex<T>* scratch, unsigned flags);
  // Plans are owned by FftwPlan (copy deleted): a Plans cannot be copied into a double destroy.

  SlabLayout layout_;
  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  std::vector<int> owner_;                                // every x-plane's rank (plane_owners)
  std::vector<std::ptrdiff_t> slab_start_, slab_count_;  // every rank's x-slab (= its y-slab)
  std::map<int, std::unique_ptr<Plans>> plans_;           // by band
  FftwPlan<T> c2r_plan_;                                  // along z over every local (x, y) row
  std::ptrdiff_t chunk_rows_ = 0;
  FftwPlan<T> chunk_plan_, last_chunk_plan_;  // along z over chunk_rows_ rows, and over the rest
  // Middle-pass buffers with several ranks, each n x local_n0 x min(band, n/2+1) complex values:
  // work_ sends the first all-to-all and then holds the x pass's input, receive_ receives.
  mutable Buffer work_, receive_;
  mutable Timing timing_;
};

extern template class PrunedShellFft<float>;
extern template class PrunedShellFft<double>;

// The band of a shell whose modes satisfy |n| < hi (|n| in units of k_f): every component is below
// it; clamped to [1, n/2 + 1].
int shell_band(double hi, std::ptrdiff_t n);

}  // namespace bispec
