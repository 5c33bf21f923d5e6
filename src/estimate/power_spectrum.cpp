#include "bispec/estimate/power_spectrum.hpp"

#include <cmath>
#include <complex>
#include <cstdint>
#include <vector>

#include "bispec/shells/shell_modes.hpp"

namespace bispec {

PowerSpectrumTable measure_power_spectrum(const SlabField<double>& delta, const Binning& binning, double p_shot,
                                          MPI_Comm comm) {
  return measure_cross_power(delta, delta, binning, p_shot, comm);
}

PowerSpectrumTable measure_cross_power(const SlabField<double>& field_a, const SlabField<double>& field_b,
                                       const Binning& binning, double p_shot, MPI_Comm comm,
                                       const ModeWeight& weight) {
  return measure_cross_power(field_a, field_b, binning, p_shot, comm, std::vector<ModeWeight>{weight}).front();
}

namespace {

// The tables of the weights from the reduced sums: per bin Σ|n| and the mode count, and per weight w
// Σ w(n) Re(a_n b_n^*) and Σ w(n), at (2 + 2w) nb and (3 + 2w) nb.
std::vector<PowerSpectrumTable> power_tables(const std::vector<double>& sums, const Binning& binning, double p_shot,
                                             const std::vector<ModeWeight>& weights) {
  const std::size_t nb = static_cast<std::size_t>(binning.n_power);
  const double kf = binning.kf();
  const double volume = binning.box * binning.box * binning.box;
  std::vector<PowerSpectrumTable> tables(weights.size());
  for (std::size_t w = 0; w < weights.size(); ++w) {
    PowerSpectrumTable& table = tables[w];
    const double* power = &sums[(2 + 2 * w) * nb];
    const double* weight_sum = &sums[(3 + 2 * w) * nb];
    for (std::size_t b = 0; b < nb; ++b) {
      const double count = sums[nb + b];
      const int bi = static_cast<int>(b);
      table.k_lo.push_back(binning.lo(bi) * kf);
      table.k_hi.push_back(binning.hi(bi) * kf);
      table.k_center.push_back(binning.center(bi) * kf);
      table.n_modes.push_back(static_cast<std::int64_t>(std::llround(count)));
      table.k_eff.push_back(count > 0 ? kf * sums[b] / count : NAN);
      const double shot = weights[w].is_unit() ? p_shot : p_shot * weight_sum[b] / count;
      table.P.push_back(count > 0 ? volume * power[b] / count - shot : NAN);
    }
  }
  return tables;
}

}  // namespace

std::vector<PowerSpectrumTable> measure_cross_power(const SlabField<double>& field_a, const SlabField<double>& field_b,
                                                    const Binning& binning, double p_shot, MPI_Comm comm,
                                                    const std::vector<ModeWeight>& weights) {
  const SlabLayout& layout = field_a.layout();
  const bool same = &field_a == &field_b;
  const std::ptrdiff_t n = layout.n;
  const std::size_t nb = static_cast<std::size_t>(binning.n_power), nw = weights.size();
  // Σ|n| and the mode count per bin, then Re(a b*) and Σ w per bin for each weight, reduced together.
  std::vector<double> sums((2 + 2 * nw) * nb, 0.0);
  const std::complex<double>*modes_a = field_a.modes(), *modes_b = field_b.modes();
  for (std::ptrdiff_t xl = 0; xl < layout.local_n0; ++xl) {
    const std::int64_t nx = signed_mode(layout.local_0_start + xl, n);
    for (std::ptrdiff_t y = 0; y < n; ++y) {
      const std::int64_t ny = signed_mode(y, n);
      for (std::ptrdiff_t kz = 0; kz < layout.nz_complex(); ++kz) {
        const std::int64_t n2 = nx * nx + ny * ny + static_cast<std::int64_t>(kz) * kz;
        const int b = binning.bin_of(n2);
        if (b < 0) continue;
        const double w = mode_multiplicity(kz, n);
        const std::size_t bb = static_cast<std::size_t>(b);
        const std::size_t at = layout.complex_index(xl, y, kz);
        const double norm = std::sqrt(static_cast<double>(n2));
        const double product = same ? std::norm(modes_a[at]) : (modes_a[at] * std::conj(modes_b[at])).real();
        sums[bb] += w * norm;
        sums[nb + bb] += w;
        const ModeVector mode{nx, ny, static_cast<std::int64_t>(kz), norm};
        for (std::size_t k = 0; k < nw; ++k) {
          const double wn = weights[k].is_unit() ? 1.0 : weights[k](mode);
          sums[(2 + 2 * k) * nb + bb] += w * wn * product;
          sums[(3 + 2 * k) * nb + bb] += w * wn;
        }
      }
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), static_cast<int>(sums.size()), MPI_DOUBLE, MPI_SUM, comm);
  return power_tables(sums, binning, p_shot, weights);
}

ShotNoiseExcess shot_noise_excess(const PowerSpectrumTable& table, double p_shot) {
  ShotNoiseExcess excess;
  if (!(p_shot > 0)) return excess;
  for (std::size_t b = 0; b < table.size(); ++b) {
    // Measured (raw) power P + P_shot below P_shot, i.e. P < 0 (docs/conventions.md: Estimators).
    if (table.n_modes[b] == 0 || !(table.P[b] + p_shot < p_shot)) continue;
    if (excess.bins++ == 0) excess.first_k = table.k_eff[b];
  }
  return excess;
}

}  // namespace bispec
