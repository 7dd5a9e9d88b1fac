#include "aquavis/planner/stop_condition.h"

namespace aquavis {

const char* ToString(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "none";
    case StopReason::kDeadline:
      return "deadline";
    case StopReason::kCancelled:
      return "cancelled";
    case StopReason::kShutdown:
      return "shutdown";
  }
  return "unknown";
}

StopCondition StopCondition::Deadline(Clock::time_point deadline) {
  StopCondition c;
  auto t = std::make_shared<Term>();
  t->reason = StopReason::kDeadline;
  t->deadline = deadline;
  c.terms_.push_back(std::move(t));
  return c;
}

StopCondition StopCondition::Flag(const std::atomic<bool>* flag, StopReason reason) {
  StopCondition c;
  auto t = std::make_shared<Term>();
  t->reason = reason;
  t->flag = flag;
  c.terms_.push_back(std::move(t));
  return c;
}

StopCondition StopCondition::Predicate(std::function<bool()> predicate, StopReason reason) {
  StopCondition c;
  auto t = std::make_shared<Term>();
  t->reason = reason;
  t->predicate = std::move(predicate);
  c.terms_.push_back(std::move(t));
  return c;
}

StopCondition StopCondition::operator||(const StopCondition& other) const {
  StopCondition c = *this;
  c.terms_.insert(c.terms_.end(), other.terms_.begin(), other.terms_.end());
  return c;
}

StopReason StopCondition::Check() const {
  for (const auto& t : terms_) {
    if (t->deadline != Clock::time_point::max() && Clock::now() >= t->deadline) return t->reason;
    if (t->flag && t->flag->load(std::memory_order_relaxed)) return t->reason;
    if (t->predicate && t->predicate()) return t->reason;
  }
  return StopReason::kNone;
}

}  // namespace aquavis
