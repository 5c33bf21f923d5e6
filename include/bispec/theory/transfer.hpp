#pragma once
// Matter transfer functions T(k), k in h/Mpc, normalised to T(k → 0) = 1 (docs/conventions.md: Initial conditions): the Eisenstein &
// Hu (1998, ApJ 496, 605; "EH98") fitting formula with baryon acoustic oscillations, its no-wiggle
// form, and a table read from a CAMB transfer file. Chosen by name with make_transfer().
#include <mpi.h>

#include <memory>
#include <string>
#include <vector>

#include "bispec/theory/cosmology.hpp"

namespace bispec {

class TransferFunction {
 public:
  virtual ~TransferFunction() = default;
  virtual double operator()(double k_hmpc) const = 0;
  // "eh98", "eh98-nowiggle" or the file name.
  virtual std::string name() const = 0;
};

// EH98 §3, eqs. 2–24: baryons + CDM with the acoustic oscillations and Silk damping.
class EisensteinHuTransfer final : public TransferFunction {
 public:
  explicit EisensteinHuTransfer(const CosmologyParams& params);
  double operator()(double k_hmpc) const override;
  std::string name() const override { return "eh98"; }
  double sound_horizon_mpc() const { return sound_horizon_; }  // EH98 eq. 6, Mpc

 private:
  double h_, f_baryon_, f_cdm_;
  double k_equality_, sound_horizon_, k_silk_;  // 1/Mpc, Mpc, 1/Mpc
  double alpha_c_, beta_c_, alpha_b_, beta_b_, beta_node_;
};

// EH98 §4.2, eqs. 26 and 28–31: the shape without oscillations ("no-wiggle").
class EisensteinHuNoWiggleTransfer final : public TransferFunction {
 public:
  explicit EisensteinHuNoWiggleTransfer(const CosmologyParams& params);
  double operator()(double k_hmpc) const override;
  std::string name() const override { return "eh98-nowiggle"; }

 private:
  double h_, omega_m_h2_, theta_cmb_sq_, alpha_gamma_, sound_horizon_fit_;
};

// A CAMB transfer file: whitespace columns, '#' comments; with 2 columns `k/h T`, with 7 or more the
// CAMB layout whose 7th column is the total matter T. Normalised by its first row, which must lie at
// k <= 1e-3 h/Mpc where T is flat; a cubic spline in (ln k, ln T) in between; T = 1 below the first
// row and a power law through the last two rows above the last.
class TabulatedTransfer final : public TransferFunction {
 public:
  explicit TabulatedTransfer(const std::string& path);
  // The same from rows already read (k increasing, T > 0, the first k <= 1e-3 h/Mpc); `name` labels it
  // and names the source in errors.
  TabulatedTransfer(std::string name, const std::vector<double>& k, const std::vector<double>& T);
  double operator()(double k_hmpc) const override;
  std::string name() const override { return path_; }

 private:
  void fit(const std::vector<double>& k, const std::vector<double>& T);

  std::string path_;
  std::vector<double> ln_k_, ln_T_, second_derivative_;
};

// A linear P(k) table at z = 0 (whitespace `k/h P` in h/Mpc and (Mpc/h)³, '#' comments) read as the
// paper's model P = M² P_φ (docs/conventions.md: Initial conditions): T(k) = √(P / (M₁² P_φ₁)) with M₁, P_φ₁ the factors for T = 1 and
// A_φ = 1, normalised at the first row (k <= 1e-3 h/Mpc) so that T(k → 0) = 1, and A_φ the square of
// that normalisation. `cosmology` gives h, Ωm, ns and k0 (its A_phi is ignored).
struct PowerTableModel {
  std::unique_ptr<TransferFunction> transfer;
  double A_phi = 0;
};
PowerTableModel read_power_table(const std::string& path, const CosmologyParams& cosmology);

// "eh98", "eh98-nowiggle", or else the path of a CAMB transfer file (an unreadable path's error
// lists the two built-in names).
std::unique_ptr<TransferFunction> make_transfer(const std::string& name, const CosmologyParams& params);
// Collective, the same with a file read by rank 0 only and its table broadcast: every rank fits the
// same rows, whatever its own view of the file system.
std::unique_ptr<TransferFunction> make_transfer(const std::string& name, const CosmologyParams& params,
                                                MPI_Comm comm);

}  // namespace bispec
