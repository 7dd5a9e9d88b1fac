// The one composable stop condition (stop_condition.h): each kind alone, composition in order,
// copies sharing their flag, and the names of the reasons.
#include "aquavis/planner/stop_condition.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace aquavis {
namespace {

using Clock = StopCondition::Clock;

TEST(StopConditionTest, NeverStops) {
  EXPECT_EQ(StopCondition().Check(), StopReason::kNone);
  EXPECT_FALSE(StopCondition::Never().ShouldStop());
}

TEST(StopConditionTest, ADeadlineStopsOnceItHasPassed) {
  EXPECT_EQ(StopCondition::Deadline(Clock::now() - std::chrono::seconds(1)).Check(),
            StopReason::kDeadline);
  const StopCondition later = StopCondition::Deadline(Clock::now() + std::chrono::hours(1));
  EXPECT_EQ(later.Check(), StopReason::kNone);
  const StopCondition soon = StopCondition::Deadline(Clock::now() + std::chrono::milliseconds(20));
  EXPECT_FALSE(soon.ShouldStop());
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  EXPECT_EQ(soon.Check(), StopReason::kDeadline);
}

TEST(StopConditionTest, AFlagStopsWithItsReasonAndCopiesSeeTheSameFlag) {
  std::atomic<bool> flag{false};
  const StopCondition a = StopCondition::Flag(&flag);
  const StopCondition b = a;  // copies share the flag, not a snapshot
  const StopCondition shutdown = StopCondition::Flag(&flag, StopReason::kShutdown);
  EXPECT_FALSE(a.ShouldStop());
  flag = true;
  EXPECT_EQ(a.Check(), StopReason::kCancelled);
  EXPECT_EQ(b.Check(), StopReason::kCancelled);
  EXPECT_EQ(shutdown.Check(), StopReason::kShutdown);
}

TEST(StopConditionTest, APredicateIsAskedEveryCheck) {
  int calls = 0;
  const StopCondition p = StopCondition::Predicate([&] { return ++calls >= 3; });
  EXPECT_FALSE(p.ShouldStop());
  EXPECT_FALSE(p.ShouldStop());
  EXPECT_EQ(p.Check(), StopReason::kCancelled);
  EXPECT_EQ(calls, 3);
}

TEST(StopConditionTest, CombinedConditionsReportTheFirstThatHoldsInTheOrderCombined) {
  std::atomic<bool> cancel{false}, shutdown{false};
  const StopCondition c = StopCondition::Flag(&cancel) ||
                          StopCondition::Flag(&shutdown, StopReason::kShutdown) ||
                          StopCondition::Deadline(Clock::now() + std::chrono::hours(1));
  EXPECT_EQ(c.Check(), StopReason::kNone);
  shutdown = true;
  EXPECT_EQ(c.Check(), StopReason::kShutdown);
  cancel = true;  // earlier in the combination: it wins
  EXPECT_EQ(c.Check(), StopReason::kCancelled);
  const StopCondition past = StopCondition::Deadline(Clock::now() - std::chrono::seconds(1)) ||
                             StopCondition::Flag(&cancel);
  EXPECT_EQ(past.Check(), StopReason::kDeadline);
  // Combining with "never" changes nothing.
  EXPECT_EQ((StopCondition::Never() || StopCondition::Flag(&cancel)).Check(),
            StopReason::kCancelled);
}

TEST(StopConditionTest, EveryReasonHasAName) {
  EXPECT_STREQ(ToString(StopReason::kNone), "none");
  EXPECT_STREQ(ToString(StopReason::kDeadline), "deadline");
  EXPECT_STREQ(ToString(StopReason::kCancelled), "cancelled");
  EXPECT_STREQ(ToString(StopReason::kShutdown), "shutdown");
}

}  // namespace
}  // namespace aquavis
