// Redshift-space positions (docs/conventions.md: Redshift space): the shift v_pec/(aH) from Gadget's u,
// against the definition written out with the project's own H(z), on the chosen axis only, wrapped.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bispec/core/error.hpp"
#include "bispec/pipeline/redshift_space_positions.hpp"
#include "bispec/theory/cosmology.hpp"

namespace bispec {
namespace {

TEST(RedshiftSpacePositions, ShiftIsPeculiarVelocityOverAH) {
  const Background bg{CosmologyParams{}};
  for (const double z : {0.0, 1.0, 49.0}) {
    const double a = 1 / (1 + z);
    // u = 300 km/s is a peculiar velocity of 300 √a km/s; aH in km/s per comoving Mpc/h.
    const double v_pec = 300 * std::sqrt(a), aH = a * 100 * bg.hubble_rate(z);
    EXPECT_NEAR(300 * redshift_space_shift_per_velocity(a, bg.hubble_rate(z)), v_pec / aH, 1e-12);
  }
  // Today, with E = 1: 100 km/s moves an object by 1 Mpc/h.
  EXPECT_DOUBLE_EQ(100 * redshift_space_shift_per_velocity(1.0, 1.0), 1.0);
  EXPECT_THROW(redshift_space_shift_per_velocity(0.0, 1.0), Error);
}

TEST(RedshiftSpacePositions, MovesOnlyTheLineOfSightAndWraps) {
  const double box = 100;
  std::vector<double> pos = {10, 20, 30, 95, 50, 1}, vel = {100, 200, -300, 1000, 0, -200};
  const std::size_t crossed = shift_to_redshift_space(pos.data(), vel.data(), 2, 2, 0.01, box);
  EXPECT_EQ(crossed, 1u);
  EXPECT_DOUBLE_EQ(pos[0], 10);
  EXPECT_DOUBLE_EQ(pos[1], 20);
  EXPECT_DOUBLE_EQ(pos[2], 27);
  EXPECT_DOUBLE_EQ(pos[3], 95);
  EXPECT_DOUBLE_EQ(pos[4], 50);
  EXPECT_DOUBLE_EQ(pos[5], 99);  // 1 − 2 wrapped into [0, 100)
  std::vector<double> px = {99, 0, 0};
  const std::vector<double> vx = {300, 7, 7};
  EXPECT_EQ(shift_to_redshift_space(px.data(), vx.data(), 1, 0, 0.01, box), 1u);
  EXPECT_DOUBLE_EQ(px[0], 2);
  EXPECT_DOUBLE_EQ(px[1], 0);
}

}  // namespace
}  // namespace bispec
