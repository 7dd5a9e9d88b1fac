// The choice of the answer (planner/src/planning/answer_choice.h).
#include "planning/answer_choice.h"

#include <gtest/gtest.h>

namespace aquavis::internal {
namespace {

Candidate C(const char* init, bool converged, bool refined, double cost, double m) {
  return {{}, init, converged, refined, cost, m};
}

TEST(AnswerChoiceTest, TheBaselineIsTheFirstConvergedAquaNavCandidate) {
  EXPECT_FALSE(ChooseAnswer({}).has_value());
  const std::vector<Candidate> s = {C("straight", false, false, 1.0, 0.2),
                                    C("rrt_connect", true, false, 5.0, 0.1),
                                    C("detour_left", true, false, 2.0, 0.3)};
  EXPECT_EQ(*Baseline(s), 1u);
  EXPECT_EQ(*ChooseAnswer(s), 1u);
  // No converged one: the cheapest.
  const std::vector<Candidate> u = {C("straight", false, false, 3.0, 0.2),
                                    C("rrt_connect", false, false, 2.0, 0.1)};
  EXPECT_EQ(*ChooseAnswer(u), 1u);
}

TEST(AnswerChoiceTest, ARefinementReplacesTheBaselineOnlyIfItSeesAtLeastAsMuch) {
  std::vector<Candidate> s = {C("straight", true, false, 4.0, 0.5),
                              C("straight", true, true, 1.0, 0.4)};
  EXPECT_EQ(*ChooseAnswer(s), 0u);  // cheaper but sees less
  s[1].m = 0.5;
  EXPECT_EQ(*ChooseAnswer(s), 1u);
  s.push_back(C("straight", false, true, 0.5, 0.9));
  EXPECT_EQ(*ChooseAnswer(s), 1u);  // converged refinements first
}

}  // namespace
}  // namespace aquavis::internal
