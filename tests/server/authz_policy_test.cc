// The --authz-policy file: parsing (errors name the file and the line) and the decision rule.
#include "authz_policy.h"

#include <gtest/gtest.h>

namespace aquavis::service {
namespace {

TEST(AuthzPolicyTest, RulesAllowListedIdentitiesPerMethod) {
  const auto p = AuthzPolicy::Parse(
      "# comment\n\nPlan cn:a san:spiffe://x/b  # trailing comment\n* cn:admin\n"
      "EvaluateTrajectory *\n",
      "p");
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(p->rules(), 3u);
  EXPECT_TRUE(p->Allows("Plan", {"cn:a"}));
  EXPECT_TRUE(p->Allows("Plan", {"cn:z", "san:spiffe://x/b"}));
  EXPECT_FALSE(p->Allows("Plan", {"cn:b"}));
  EXPECT_FALSE(p->Allows("ExtractObjectives", {"cn:a"}));
  EXPECT_TRUE(p->Allows("ExtractObjectives", {"cn:admin"}));    // the * method
  EXPECT_TRUE(p->Allows("EvaluateTrajectory", {"cn:anyone"}));  // the * identity
  EXPECT_FALSE(p->Allows("EvaluateTrajectory", {}));  // * still needs a verified certificate
  EXPECT_FALSE(p->Allows("Plan", {"cn:A"}));          // exact match
}

TEST(AuthzPolicyTest, AnEmptyPolicyDeniesEverything) {
  const auto p = AuthzPolicy::Parse("# nobody\n", "p");
  ASSERT_TRUE(p.ok());
  EXPECT_FALSE(p->Allows("Plan", {"cn:a"}));
}

TEST(AuthzPolicyTest, ErrorsNameTheFileAndTheLine) {
  EXPECT_EQ(AuthzPolicy::Parse("Plan cn:a\nPlann cn:a\n", "f.txt").status().message(),
            "f.txt:2: method: unknown method 'Plann' (Plan, ExtractObjectives, "
            "EvaluateTrajectory or *)");
  EXPECT_EQ(AuthzPolicy::Parse("Plan CN=a\n", "f.txt").status().message(),
            "f.txt:1: identity: 'CN=a' is not cn:NAME, san:VALUE or *");
  EXPECT_EQ(AuthzPolicy::Parse("\n\nPlan   # nobody\n", "f.txt").status().message(),
            "f.txt:3: identity: rule for Plan lists no identity");
  EXPECT_EQ(AuthzPolicy::Parse("Plan cn:\n", "f.txt").status().message(),
            "f.txt:1: identity: 'cn:' is not cn:NAME, san:VALUE or *");
}

}  // namespace
}  // namespace aquavis::service
