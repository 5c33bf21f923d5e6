#pragma once
// Flat ΛCDM background for the theory predictions (docs/conventions.md: Default cosmology): parameters, expansion rate and the
// linear growth factor D(z) with its logarithmic rate f(z).
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bispec {

// docs/conventions.md: Default cosmology defaults: the cosmology of the paper's simulations.
struct CosmologyParams {
  double h = 0.7;
  double omega_m = 0.279;  // baryons + CDM
  double omega_b = 0.0462;
  double ns = 0.96;
  double A_phi = 7.96e-10;       // Δ²_φ at the pivot k0 (docs/conventions.md: Initial conditions)
  double k0_mpc = 0.02;          // pivot in 1/Mpc, not h/Mpc (docs/conventions.md: Initial conditions)
  double T_cmb = 2.7255;         // K; enters only EH98
  std::optional<double> sigma8;  // if set, A_phi is rescaled so that σ8(z = 0) equals it

  double omega_lambda() const { return 1.0 - omega_m; }  // flat
  double k0_hmpc() const { return k0_mpc / h; }
  // Throws bispec::Error naming the flag of the first parameter out of range.
  void validate() const;
  // `name: value` pairs (the names are the command-line flags without "--"), for logs and headers.
  std::vector<std::pair<std::string, std::string>> describe() const;
};

// H0 in h/Mpc with c = 1 (docs/conventions.md: Initial conditions).
inline constexpr double kHubbleOverC = 1.0 / 2997.92458;

// Growth in flat ΛCDM with matter and Λ only: radiation is left out, so that D(z)(1+z) → 1 deep in
// matter domination holds exactly as docs/conventions.md: Initial conditions normalises it.
class Background {
 public:
  explicit Background(const CosmologyParams& params);

  // E(z) = H(z)/H0.
  double hubble_rate(double z) const;
  // D(z) = (5/2) Ωm E(a) ∫_0^a da' / (a' E(a'))³, the growing mode of the ΛCDM linear growth equation
  // (e.g. Heath 1977; Peebles 1980 §10), normalised so that D → a = 1/(1+z) in matter domination.
  double growth_factor(double z) const;
  // f = dlnD/dlna = −(3/2) Ωm(a) + (5/2) Ωm / (a² E² D), differentiating the integral form above.
  double growth_rate(double z) const;

 private:
  double omega_m_, omega_lambda_;
};

}  // namespace bispec
