#include "aquavis/planner/optimizer_options.h"

#include "validation.h"

namespace aquavis {

const char* ToString(CollisionForm form) {
  return form == CollisionForm::kConstraint ? "constraint" : "penalty";
}

const char* ToString(HessianMode mode) {
  switch (mode) {
    case HessianMode::kHybrid:
      return "hybrid";
    case HessianMode::kLimitedMemory:
      return "limited_memory";
    case HessianMode::kGaussNewton:
      return "gauss_newton";
  }
  return "unknown";
}

Status CostWeights::Validate(const std::string& prefix) const {
  using internal::CheckNonNegative;
  AQUAVIS_RETURN_IF_ERROR(CheckNonNegative(prefix + "t_w", t_w));
  AQUAVIS_RETURN_IF_ERROR(CheckNonNegative(prefix + "r_w", r_w));
  AQUAVIS_RETURN_IF_ERROR(CheckNonNegative(prefix + "o_w", o_w));
  AQUAVIS_RETURN_IF_ERROR(CheckNonNegative(prefix + "d_w", d_w));
  AQUAVIS_RETURN_IF_ERROR(CheckNonNegative(prefix + "a_w", a_w));
  AQUAVIS_RETURN_IF_ERROR(CheckNonNegative(prefix + "v_w", v_w));
  return Status::Ok();
}

Status OptimizerOptions::Validate(const std::string& prefix) const {
  if (states < 3 || states > 500) {
    return Status::InvalidArgument(prefix + "states",
                                   "must be in [3, 500], got " + std::to_string(states));
  }
  AQUAVIS_RETURN_IF_ERROR(internal::CheckPositive(prefix + "collision_margin", collision_margin));
  AQUAVIS_RETURN_IF_ERROR(
      internal::CheckPositive(prefix + "visibility_temperature", visibility_temperature));
  AQUAVIS_RETURN_IF_ERROR(
      internal::CheckPositive(prefix + "collision_temperature", collision_temperature));
  AQUAVIS_RETURN_IF_ERROR(internal::CheckNonNegative(prefix + "align_epsilon", align_epsilon));
  if (max_iterations < 1 || max_iterations > 100000) {
    return Status::InvalidArgument(prefix + "max_iterations",
                                   "must be in [1, 100000], got " + std::to_string(max_iterations));
  }
  AQUAVIS_RETURN_IF_ERROR(internal::CheckPositive(prefix + "tolerance", tolerance));
  if (gauss_newton_iterations < 1 || gauss_newton_iterations > 1000) {
    return Status::InvalidArgument(
        prefix + "gauss_newton_iterations",
        "must be in [1, 1000], got " + std::to_string(gauss_newton_iterations));
  }
  if (outer_iterations < 1 || outer_iterations > 20) {
    return Status::InvalidArgument(prefix + "outer_iterations",
                                   "must be in [1, 20], got " + std::to_string(outer_iterations));
  }
  if (stall_iterations < 0 || stall_iterations > 100000) {
    return Status::InvalidArgument(
        prefix + "stall_iterations",
        "must be in [0, 100000], got " + std::to_string(stall_iterations));
  }
  AQUAVIS_RETURN_IF_ERROR(
      internal::CheckOpen(prefix + "stall_improvement", stall_improvement, 0, 1, "(0, 1)"));
  AQUAVIS_RETURN_IF_ERROR(internal::CheckPositive(prefix + "stall_feasibility", stall_feasibility));
  return Status::Ok();
}

}  // namespace aquavis
