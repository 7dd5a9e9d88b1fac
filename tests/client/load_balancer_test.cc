// The power of two choices (client/include/aquavis/client/load_balancer.h) alone: the less loaded
// of two draws wins, a recent refusal counts against its server, every server is drawn.
#include "aquavis/client/load_balancer.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace aquavis::client {
namespace {

TEST(LoadBalancerTest, WithTwoServersTheLessLoadedAlwaysWins) {
  LoadBalancer lb(2);
  for (int i = 0; i < 3; ++i) lb.Begin(0);  // three calls in flight on server 0
  for (int i = 0; i < 50; ++i) {
    const LoadBalancer::Choice c = lb.Pick();
    EXPECT_EQ(c.server, 1u);
    EXPECT_EQ(c.fallback, 0u);
    lb.Done(1, grpc::StatusCode::OK);
  }
  EXPECT_EQ(lb.in_flight(0), 3);
  EXPECT_EQ(lb.in_flight(1), 0);
}

TEST(LoadBalancerTest, ARecentRefusalCountsAgainstItsServerThenFades) {
  LoadBalancerOptions o;
  o.refusal_memory = 0.2;
  o.refusal_penalty = 2;
  LoadBalancer lb(2, o);
  lb.Begin(0);
  lb.Done(0, grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(lb.Load(0), 2);
  lb.Begin(1);  // one in flight on 1 is still less than a fresh refusal on 0
  EXPECT_EQ(lb.Pick().server, 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(lb.Load(0), 0);
  EXPECT_EQ(lb.Pick().server, 0u);  // 0 now, against 2 in flight on 1
}

// With equal loads every server is drawn, each about equally often (binomial: 4000 picks over 4
// servers, 1000 expected each, sd 27; a 200 window is over 7 sd).
TEST(LoadBalancerTest, EqualLoadsSpreadOverEveryServer) {
  LoadBalancer lb(4);
  std::vector<int> count(4, 0);
  for (int i = 0; i < 4000; ++i) {
    const LoadBalancer::Choice c = lb.Pick();
    ASSERT_LT(c.server, 4u);
    ASSERT_NE(c.server, c.fallback);
    ++count[c.server];
    lb.Done(c.server, grpc::StatusCode::OK);
  }
  for (int n : count) {
    EXPECT_GT(n, 800);
    EXPECT_LT(n, 1200);
  }
}

// Fresh hints from both draws: the call goes where it would wait least, so an idle server that
// admits one call (wait 1) wins over one whose only worker has 3 calls (wait 4), and a full one
// (or one that just refused) is left alone; with one hint missing, or once they are older than
// hint_memory, the calls in flight decide.
TEST(LoadBalancerTest, LoadHintsSendTheCallWhereItWaitsLeast) {
  LoadBalancerOptions o;
  o.hint_memory = 0.2;
  LoadBalancer lb(2, o);
  lb.Report(0, {0, 1, 1});
  EXPECT_FALSE(lb.Wait(1));  // no hint from server 1 yet
  lb.Report(1, {3, 7, 1});
  ASSERT_TRUE(lb.Wait(0) && lb.Wait(1));
  EXPECT_DOUBLE_EQ(*lb.Wait(0), 1.0);
  EXPECT_DOUBLE_EQ(*lb.Wait(1), 4.0);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(lb.Pick().server, 0u);
    lb.Done(0, grpc::StatusCode::OK);
  }
  lb.Report(0, {1, 1, 1});  // full: it would refuse
  EXPECT_GT(*lb.Wait(0), 1000);
  EXPECT_EQ(lb.Pick().server, 1u);
  lb.Done(1, grpc::StatusCode::OK);
  lb.Report(1, {3, 8, 2});  // two workers: (3 + 1) / 2
  EXPECT_DOUBLE_EQ(*lb.Wait(1), 2.0);
  for (int i = 0; i < 5; ++i) lb.Begin(1);  // more in flight than its hint: the count counts
  EXPECT_DOUBLE_EQ(*lb.Wait(1), 3.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(lb.Wait(0));
  EXPECT_EQ(lb.Pick().server, 0u);  // stale hints: 0 in flight against 5
  LoadBalancerOptions off;
  off.hint_memory = 0;
  LoadBalancer ignoring(2, off);
  ignoring.Report(0, {5, 6, 1});
  EXPECT_FALSE(ignoring.Wait(0));
  LoadBalancer strict(2, o);  // nonsense is not stored
  strict.Report(0, {2, 1, 3});
  strict.Report(1, {0, 0, 0});
  EXPECT_FALSE(strict.Wait(0));
  EXPECT_FALSE(strict.Wait(1));
}

TEST(LoadBalancerTest, OnlyAWellFormedHintIsRead) {
  const auto h = LoadBalancer::ParseHint("3/8/2");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->admitted, 3);
  EXPECT_EQ(h->capacity, 8);
  EXPECT_EQ(h->workers, 2);
  for (const char* bad : {"", "3", "3/8", "/8/2", "3//2", "3/8/", "3/8/0", "3/1/2", "-1/8/2",
                          "3/8/2/1", "a/8/2", "3 /8/2", "99999999999999/8/2", "2000000/8/2"}) {
    EXPECT_FALSE(LoadBalancer::ParseHint(bad)) << bad;
  }
}

// A server the client cannot reach carries the penalty: never drawn while another is reachable,
// the calls in flight decide again when both are unreachable, and it is back once reachable.
TEST(LoadBalancerTest, AnUnreachableServerIsLeftAloneWhileAnotherIsReachable) {
  LoadBalancer lb(2);
  lb.SetReachable(0, false);
  for (int i = 0; i < 3; ++i) lb.Begin(1);  // even with calls in flight on the other
  for (int i = 0; i < 30; ++i) {
    const LoadBalancer::Choice c = lb.Pick();
    EXPECT_EQ(c.server, 1u);
    EXPECT_EQ(c.fallback, 0u);
    lb.Done(1, grpc::StatusCode::OK);
  }
  lb.SetReachable(1, false);
  EXPECT_EQ(lb.Pick().server, 0u);  // both down: 0 in flight against 3
  lb.Done(0, grpc::StatusCode::UNAVAILABLE);
  lb.SetReachable(0, true);
  lb.SetReachable(1, true);
  EXPECT_EQ(lb.Load(0), 0);
  EXPECT_EQ(lb.Pick().server, 0u);
}

TEST(LoadBalancerTest, OneServerIsItsOwnFallback) {
  LoadBalancer lb(1);
  const LoadBalancer::Choice c = lb.Pick();
  EXPECT_EQ(c.server, 0u);
  EXPECT_EQ(c.fallback, 0u);
  EXPECT_EQ(lb.in_flight(0), 1);
}

}  // namespace
}  // namespace aquavis::client
