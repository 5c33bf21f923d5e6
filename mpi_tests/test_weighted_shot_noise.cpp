// The weighted shot noise of docs/conventions.md: Estimators against a Poisson catalogue with random
// weights, read through the .npy reader: P − P_shot and B − B_shot must average to zero within 3σ over
// shells and triangles, σ from the Gaussian variance. NGP without deconvolution puts every object on
// a mesh node, where the expectations are exact for uniform positions: E|δ_k|² = Σw²/(Σw)² and
// E[δ_k1 δ_k2 δ_k3] = Σw³/(Σw)³ for k1 + k2 + k3 = 0 (no aliasing correction enters).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "bispec/pipeline/measure_params.hpp"
#include "bispec/pipeline/measure.hpp"
#include "mpi_test_support.hpp"
#include "npy_file.hpp"

namespace bispec {
namespace {

class WeightedShotNoiseTest : public testing::SharedTempDirTest {
 protected:
  WeightedShotNoiseTest() : SharedTempDirTest("bispec_wshot") {}
};

TEST_F(WeightedShotNoiseTest, PoissonCatalogueWithRandomWeightsHasZeroBeyondShotNoise) {
  constexpr std::size_t kObjects = 100000;
  const double box = 1000.0;
  const std::string file = path("poisson.npy");
  // Exponential weights: <w²>/<w>² = 2 and <w³>/<w>³ = 6, where equal weights have 1 and 1. (Heavier
  // tails tell the formulas apart more per triangle but correlate all triangles through the
  // six-point shot noise, V⁴ Σw⁶/(Σw)⁶, which var_gauss does not hold.)
  double sum_w = 0, sum_w2 = 0, sum_w3 = 0;
  {
    std::mt19937_64 rng(20240917);
    std::uniform_real_distribution<double> uniform(0.0, box);
    std::exponential_distribution<double> exponential(1.0);
    std::vector<double> rows(4 * kObjects);
    for (std::size_t i = 0; i < kObjects; ++i) {
      for (int d = 0; d < 3; ++d) rows[4 * i + static_cast<std::size_t>(d)] = uniform(rng);
      const double w = exponential(rng);
      rows[4 * i + 3] = w;
      sum_w += w;
      sum_w2 += w * w;
      sum_w3 += w * w * w;
    }
    if (root()) testing::write_npy(file, rows, 4);
  }
  MPI_Barrier(comm_);

  MeasureParams params;
  params.input = file;
  params.box = box;
  params.ngrid = 48;
  params.dk = 1;
  params.mas = MassAssignment::NGP;
  params.deconvolve = false;
  params.shot_noise = ShotNoiseMode::Poisson;
  params.cache_dir = "none";
  params.quiet = true;
  const Measurement m = run_measure(params, comm_);

  const double volume = box * box * box;
  const double p_shot = volume * sum_w2 / (sum_w * sum_w);
  EXPECT_NEAR(m.shot_noise, p_shot, 1e-9 * p_shot);
  EXPECT_EQ(m.n_particles, kObjects);

  // Inverse-variance weighted means over shells and triangles, in units of their σ: z = Σ(x/σ²)/√Σ(1/σ²).
  // P: var(P_b) = (P_b + P_shot)² / (n_modes/2), the modes counted with their negatives.
  // With the equal-weight P_shot = V/N instead, every P would be off by V Σw²/(Σw)² − V/N.
  const double p_shift = p_shot - volume / static_cast<double>(kObjects);
  double p_sum = 0, p_inverse = 0, p_sum_unweighted = 0;
  for (std::size_t b = 0; b < m.power().size(); ++b) {
    if (m.power().n_modes[b] == 0) continue;
    const double var = 2 * std::pow(m.power().P[b] + p_shot, 2) / static_cast<double>(m.power().n_modes[b]);
    p_sum += m.power().P[b] / var;
    p_sum_unweighted += (m.power().P[b] + p_shift) / var;
    p_inverse += 1 / var;
  }
  const double z_p = p_sum / std::sqrt(p_inverse), z_p_unweighted = p_sum_unweighted / std::sqrt(p_inverse);

  const double b_shot_constant = volume * volume * sum_w3 / (sum_w * sum_w * sum_w);
  // With the constant of equal weights, (V Σw²/(Σw)²)², in place of V² Σw³/(Σw)³.
  const double b_shift = b_shot_constant - p_shot * p_shot;
  double b_sum = 0, b_inverse = 0, b_sum_unweighted = 0;
  const auto& t = m.bispectrum();
  for (std::size_t r = 0; r < t.size(); ++r) {
    b_sum += t.B[r] / t.var_gauss[r];
    b_sum_unweighted += (t.B[r] + b_shift) / t.var_gauss[r];
    b_inverse += 1 / t.var_gauss[r];
    EXPECT_NEAR(t.B_shot[r], p_shot * (t.P_k1[r] + t.P_k2[r] + t.P_k3[r]) + b_shot_constant,
                1e-9 * b_shot_constant);
  }
  const double z_b = b_sum / std::sqrt(b_inverse), z_b_unweighted = b_sum_unweighted / std::sqrt(b_inverse);
  if (root())
    std::printf(
        "weighted Poisson catalogue, %zu objects, %zu P bins, %zu triangles: mean(P - P_shot) at %.2f "
        "sigma (%.0f with the equal-weight P_shot), mean(B - B_shot) at %.2f sigma (%.1f with the "
        "equal-weight "
        "B_shot)\n",
        kObjects, m.power().size(), t.size(), z_p, z_p_unweighted, z_b, z_b_unweighted);
  ASSERT_GE(t.size(), 50u);
  EXPECT_LT(std::abs(z_p), 3.0);
  EXPECT_LT(std::abs(z_b), 3.0);
  // The test tells the formulas apart: the equal-weight ones are far outside 3σ (measured: P 88 σ,
  // B 9.7-10.5 σ over five seeds, while z_b stayed within ±0.9).
  EXPECT_GT(std::abs(z_p_unweighted), 30.0);
  EXPECT_GT(std::abs(z_b_unweighted), 6.0);
}

}  // namespace
}  // namespace bispec
