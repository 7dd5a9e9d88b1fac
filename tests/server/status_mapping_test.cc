// The one status mapping (server/status_mapping.h): every planner status code, and every rule of
// PlanCallStatus, in the order the header documents them.
#include "status_mapping.h"

#include <gtest/gtest.h>

namespace aquavis::service {
namespace {

TEST(StatusMappingTest, EveryPlannerCodeHasItsGrpcCode) {
  EXPECT_EQ(ToGrpcCode(StatusCode::kOk), grpc::StatusCode::OK);
  EXPECT_EQ(ToGrpcCode(StatusCode::kInvalidArgument), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(ToGrpcCode(StatusCode::kFailedPrecondition), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(ToGrpcCode(StatusCode::kResourceExhausted), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(ToGrpcCode(StatusCode::kInternal), grpc::StatusCode::INTERNAL);
  EXPECT_EQ(ToGrpcCode(StatusCode::kCancelled), grpc::StatusCode::CANCELLED);
}

TEST(StatusMappingTest, AStatusKeepsItsMessage) {
  EXPECT_TRUE(ToGrpc(Status::Ok()).ok());
  const grpc::Status bad = ToGrpc(Status::InvalidArgument("options.states", "must be >= 3"));
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(bad.error_message().find("options.states"), std::string::npos);
  EXPECT_NE(bad.error_message().find("must be >= 3"), std::string::npos);
  const grpc::Status big = ToGrpc(Status::ResourceExhausted("over --max-points"));
  EXPECT_EQ(big.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(big.error_message(), "over --max-points");
}

TEST(StatusMappingTest, InvalidInputIsInvalidArgumentOrTheLimitsCode) {
  PlanResult r;
  r.outcome = PlanOutcome::kInvalidInput;
  r.status = Status::InvalidArgument("goal", "must be finite");
  EXPECT_EQ(PlanCallStatus(r, false).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  r.status = Status::ResourceExhausted("over --max-triangles");
  EXPECT_EQ(PlanCallStatus(r, false).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  // No status, only a reason: still INVALID_ARGUMENT, never OK.
  r.status = Status::Ok();
  r.reason = "bad";
  EXPECT_EQ(PlanCallStatus(r, true).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST(StatusMappingTest, CollisionAtTheEndsIsAFailedPreconditionWithTheReason) {
  for (PlanOutcome o : {PlanOutcome::kStartInCollision, PlanOutcome::kGoalInCollision}) {
    PlanResult r;
    r.outcome = o;
    r.reason = "start is 0.1 m from obstacle 0";
    r.stop = StopReason::kCancelled;  // the outcome decides before the stop
    EXPECT_EQ(PlanCallStatus(r, false).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
    EXPECT_EQ(PlanCallStatus(r, false).error_message(), r.reason);
  }
}

TEST(StatusMappingTest, StopsMapByTheirReasonAndTheDeadlineOnlyWhenTheCallsBinds) {
  PlanResult r;
  r.outcome = PlanOutcome::kTimeLimitSafe;
  r.stop = StopReason::kCancelled;
  EXPECT_EQ(PlanCallStatus(r, false).error_code(), grpc::StatusCode::CANCELLED);
  r.stop = StopReason::kShutdown;
  EXPECT_EQ(PlanCallStatus(r, false).error_code(), grpc::StatusCode::UNAVAILABLE);
  r.stop = StopReason::kDeadline;
  EXPECT_TRUE(PlanCallStatus(r, false).ok());  // the plan's own budget: an answer
  EXPECT_EQ(PlanCallStatus(r, true).error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
}

TEST(StatusMappingTest, EveryAnswerIsOk) {
  for (PlanOutcome o : {PlanOutcome::kConverged, PlanOutcome::kConvergedAfterRetry,
                        PlanOutcome::kIterationLimitSafe, PlanOutcome::kTimeLimitSafe,
                        PlanOutcome::kNoSafeTrajectory}) {
    PlanResult r;
    r.outcome = o;
    EXPECT_TRUE(PlanCallStatus(r, false).ok()) << ToString(o);
    EXPECT_TRUE(PlanCallStatus(r, true).ok()) << ToString(o);
  }
}

}  // namespace
}  // namespace aquavis::service

namespace aquavis::service {
namespace {

TEST(StatusMappingTest, CloudsNotHeldNamesTheFirstMissingDigestFieldAndAsksForTheCloud) {
  const grpc::Status obstacles = CloudsNotHeld({"obstacle_cloud", "feature_cloud"}, false, "why");
  EXPECT_EQ(obstacles.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(obstacles.error_message(),
            "scene.obstacle_cloud_digest: why; send scene.obstacle_cloud with its digest");
  EXPECT_EQ(CloudsNotHeld({"obstacle_cloud"}, true, "w").error_message(),
            "scene.obstacle_cloud_delta.base_digest: w; send scene.obstacle_cloud with its digest");
  EXPECT_EQ(CloudsNotHeld({"feature_cloud"}, true, "w").error_message(),
            "scene.feature_cloud_digest: w; send scene.feature_cloud with its digest");
}

}  // namespace
}  // namespace aquavis::service
