// FftwPlan, the one owner of an FFTW plan (include/bispec/fft/fftw_plan.hpp): copy is impossible (a
// copied handle would be destroyed twice), a move hands the plan over and leaves the source empty,
// and the transforms built on it (SlabFft, PrunedShellFft) are not copyable either.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <type_traits>
#include <utility>

#include "bispec/fft/fftw_plan.hpp"
#include "bispec/fft/pruned_shell_fft.hpp"
#include "bispec/fft/slab_fft.hpp"

namespace bispec {
namespace {

template <class T>
constexpr bool one_owner = !std::is_copy_constructible_v<T> && !std::is_copy_assignable_v<T> &&
                           std::is_nothrow_move_constructible_v<T>;
static_assert(one_owner<FftwPlan<double>> && one_owner<FftwPlan<float>>);
static_assert(std::is_nothrow_move_assignable_v<FftwPlan<double>>);
static_assert(one_owner<SlabFft<double>> && one_owner<SlabFft<float>>);
static_assert(!std::is_copy_constructible_v<PrunedShellFft<double>> &&
              !std::is_copy_assignable_v<PrunedShellFft<float>>);

// A 4-point backward DFT of a delta at 0 gives all ones: the plan still works after being moved.
TEST(FftwPlan, MoveHandsThePlanOverAndEmptiesTheSource) {
  fftw_complex* data = fftw_alloc_complex(4);
  FftwPlan<double> plan(fftw_plan_dft_1d(4, data, data, FFTW_BACKWARD, FFTW_ESTIMATE));
  ASSERT_TRUE(plan);
  const fftw_plan handle = plan.get();

  FftwPlan<double> moved(std::move(plan));
  EXPECT_FALSE(plan);  // NOLINT(bugprone-use-after-move): the moved-from state is the point
  EXPECT_EQ(moved.get(), handle);

  FftwPlan<double> assigned(fftw_plan_dft_1d(4, data, data, FFTW_FORWARD, FFTW_ESTIMATE));
  assigned = std::move(moved);  // the forward plan is destroyed here, the backward one taken over
  EXPECT_FALSE(moved);          // NOLINT(bugprone-use-after-move)
  EXPECT_EQ(assigned.get(), handle);

  for (int i = 0; i < 4; ++i) data[i][0] = data[i][1] = 0;
  data[0][0] = 1;
  fftw_execute(assigned.get());
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(data[i][0], 1.0) << i;
    EXPECT_DOUBLE_EQ(data[i][1], 0.0) << i;
  }
  assigned.reset();
  EXPECT_FALSE(assigned);
  assigned.reset();  // resetting an empty plan does nothing
  fftw_free(data);
}

TEST(FftwPlan, FloatPlansToo) {
  fftwf_complex* data = fftwf_alloc_complex(2);
  FftwPlan<float> plan(fftwf_plan_dft_1d(2, data, data, FFTW_FORWARD, FFTW_ESTIMATE));
  ASSERT_TRUE(plan);
  data[0][0] = 1;
  data[0][1] = 0;
  data[1][0] = 3;
  data[1][1] = 0;
  fftwf_execute(plan.get());
  EXPECT_FLOAT_EQ(data[0][0], 4.0f);
  EXPECT_FLOAT_EQ(data[1][0], -2.0f);
  FftwPlan<float> empty;
  EXPECT_FALSE(empty);
  empty = std::move(plan);
  EXPECT_TRUE(empty);
  fftwf_free(data);
}

}  // namespace
}  // namespace bispec
