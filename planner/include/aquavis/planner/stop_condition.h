// One composable stop condition (OMPL's PlannerTerminationCondition): deadline OR cancelled OR
// shutting down OR any caller predicate. Polled from Ipopt's intermediate_callback and between
// planning stages; cheap and thread-safe to poll.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <vector>

namespace aquavis {

enum class StopReason { kNone = 0, kDeadline, kCancelled, kShutdown };
/// "none", "deadline", "cancelled", "shutdown".
const char* ToString(StopReason reason);

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops.
  StopCondition() = default;
  static StopCondition Never() { return {}; }
  /// Stops at `deadline`.
  static StopCondition Deadline(Clock::time_point deadline);
  /// Stops once *flag is true; the flag must outlive every copy of the condition.
  static StopCondition Flag(const std::atomic<bool>* flag,
                            StopReason reason = StopReason::kCancelled);
  /// Stops when `predicate` returns true.
  static StopCondition Predicate(std::function<bool()> predicate,
                                 StopReason reason = StopReason::kCancelled);

  /// Either condition.
  StopCondition operator||(const StopCondition& other) const;

  /// The first reason that holds now (in the order the conditions were combined), or kNone.
  StopReason Check() const;
  bool ShouldStop() const { return Check() != StopReason::kNone; }

 private:
  struct Term {
    StopReason reason = StopReason::kNone;
    Clock::time_point deadline = Clock::time_point::max();
    const std::atomic<bool>* flag = nullptr;
    std::function<bool()> predicate;
  };
  std::vector<std::shared_ptr<const Term>> terms_;
};

}  // namespace aquavis
