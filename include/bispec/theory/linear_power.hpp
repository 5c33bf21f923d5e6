#pragma once
// The linear matter power spectrum of the paper's initial conditions (docs/conventions.md: Initial conditions, paper §2.1):
// P_φ from Δ²_φ = A_φ (k/k0)^{ns−1}, δ_L = M(k,z) Φ with M = (2/3) k² T(k) D(z)/(Ωm H0²), P_lin = M² P_φ;
// σ8(z) and the nonlinear scale k_nl of docs/conventions.md: Theory. Units: k in h/Mpc, P in (Mpc/h)³.
#include <memory>

#include "bispec/theory/cosmology.hpp"
#include "bispec/theory/transfer.hpp"

namespace bispec {

class LinearPower {
 public:
  // `transfer` gives P_lin; `no_wiggle` gives P_nowiggle (used by SC01's slope and k_nl, docs/conventions.md: Theory).
  // With params.sigma8 set, A_φ is rescaled so that σ8(0) of P_lin equals it (both spectra share A_φ).
  LinearPower(const CosmologyParams& params, std::shared_ptr<const TransferFunction> transfer,
              std::shared_ptr<const TransferFunction> no_wiggle);
  // EH98 with wiggles and its no-wiggle form.
  explicit LinearPower(const CosmologyParams& params);

  const CosmologyParams& params() const { return params_; }  // A_phi is the one used
  const Background& background() const { return background_; }
  const TransferFunction& transfer() const { return *transfer_; }

  // P_φ(k) = 2π² Δ²_φ(k)/k³ (docs/conventions.md: Initial conditions).
  double primordial_power(double k) const;
  // M(k,z) = (2/3) k² T(k) D(z) / (Ωm H0²) (paper §2.1, docs/conventions.md: Initial conditions).
  double poisson_factor(double k, double z) const;
  double poisson_factor_no_wiggle(double k, double z) const;
  // P_lin = M² P_φ (paper §2.1, P_0 = M² P_Φ).
  double linear(double k, double z) const;
  double no_wiggle(double k, double z) const;
  // n = dlnP_nw/dlnk = ns + 2 dlnT_nw/dlnk (docs/conventions.md: Theory; independent of z).
  double no_wiggle_slope(double k) const;
  // σ(R = 8 Mpc/h, z) of P_lin with the top-hat window W = 3 (sin x − x cos x)/x³.
  double sigma8(double z) const;
  // k_nl with Δ²_nw(k_nl, z) = k³ P_nw / (2π²) = 1 (docs/conventions.md: Theory); +inf if Δ²_nw < 1 up to k = 1e4 h/Mpc.
  double nonlinear_scale(double z) const;

 private:
  double sigma_top_hat(double radius, double z) const;

  CosmologyParams params_;
  Background background_;
  std::shared_ptr<const TransferFunction> transfer_, no_wiggle_;
};

}  // namespace bispec
