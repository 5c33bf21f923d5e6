#pragma once
// The one owner of an FFTW plan, FftwPlan<double> (fftw_plan) or FftwPlan<float> (fftwf_plan): every
// transform (SlabFft, PrunedShellFft) holds its plans in these, so a plan is destroyed exactly once.
// Copy is deleted (a copied handle would be destroyed twice), move transfers ownership.
#include <fftw3.h>

#include <utility>

namespace bispec {

namespace detail {
template <class T>
struct FftwPlanOf;
template <>
struct FftwPlanOf<double> {
  using type = fftw_plan;
  static void destroy(type plan) { fftw_destroy_plan(plan); }
};
template <>
struct FftwPlanOf<float> {
  using type = fftwf_plan;
  static void destroy(type plan) { fftwf_destroy_plan(plan); }
};
}  // namespace detail

template <class T>
class FftwPlan {
 public:
  using handle = typename detail::FftwPlanOf<T>::type;

  FftwPlan() = default;
  // Takes ownership of `plan` (may be null: FFTW could not plan; see operator bool).
  explicit FftwPlan(handle plan) noexcept : plan_(plan) {}
  ~FftwPlan() { reset(); }
  FftwPlan(const FftwPlan&) = delete;
  FftwPlan& operator=(const FftwPlan&) = delete;
  FftwPlan(FftwPlan&& other) noexcept : plan_(std::exchange(other.plan_, nullptr)) {}
  FftwPlan& operator=(FftwPlan&& other) noexcept {
    if (this != &other) {
      reset();
      plan_ = std::exchange(other.plan_, nullptr);
    }
    return *this;
  }

  handle get() const noexcept { return plan_; }
  explicit operator bool() const noexcept { return plan_ != nullptr; }
  // Destroys the plan now (if any).
  void reset() noexcept {
    if (plan_) detail::FftwPlanOf<T>::destroy(plan_);
    plan_ = nullptr;
  }

 private:
  handle plan_ = nullptr;
};

}  // namespace bispec
