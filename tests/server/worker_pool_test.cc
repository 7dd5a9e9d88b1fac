// The worker pool (server/worker_pool.h) with a fake worker (fake_worker.cc) instead of the
// planner: answers, start-up failure, admission, cancel of a queued job, the retry of a job whose
// worker died before accepting it, a death while running, a hang, and Stop.
#include "worker_pool.h"

#include <grpcpp/support/status.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <future>
#include <string>
#include <thread>

namespace aquavis::service {
namespace {

PoolOptions Options(int workers, int queue, const std::string& mode = "ready") {
  PoolOptions o;
  o.workers = workers;
  o.queue = queue;
  o.executable = AQUAVIS_FAKE_WORKER;
  o.args = {"fake_worker", mode};
  o.ready_timeout = 10;
  o.hang_margin = 0.5;
  return o;
}

struct Answer {
  worker::WorkerReply reply;
  double queued_s = 0;
};

// A job for `what` (fake_worker's request language), and the future of its answer.
std::unique_ptr<Job> MakeJob(std::uint64_t id, const std::string& what, std::future<Answer>* answer,
                             double budget = 5) {
  auto job = std::make_unique<Job>();
  job->id = id;
  job->request = what;
  job->time_budget = budget;
  auto promise = std::make_shared<std::promise<Answer>>();
  *answer = promise->get_future();
  job->done = [promise](const worker::WorkerReply& r, double q) { promise->set_value({r, q}); };
  return job;
}

Answer Wait(std::future<Answer>& f) {
  EXPECT_EQ(f.wait_for(std::chrono::seconds(20)), std::future_status::ready);
  return f.get();
}

TEST(WorkerPoolTest, AJobIsAnsweredWithItsWorkersReply) {
  WorkerPool pool(Options(2, 2), nullptr);
  ASSERT_TRUE(pool.Start().ok());
  EXPECT_EQ(pool.worker_pids().size(), 2u);
  std::future<Answer> a, b;
  ASSERT_EQ(pool.Submit(MakeJob(1, "echo:first", &a)), WorkerPool::Admit::kAccepted);
  ASSERT_EQ(pool.Submit(MakeJob(2, "echo:second", &b)), WorkerPool::Admit::kAccepted);
  const Answer x = Wait(a), y = Wait(b);
  EXPECT_EQ(x.reply.id(), 1u);
  EXPECT_EQ(x.reply.response(), "first");
  EXPECT_EQ(y.reply.response(), "second");
  EXPECT_EQ(x.reply.code(), 0);
}

TEST(WorkerPoolTest, AWorkerThatNeverGetsReadyFailsTheStartWithAReason) {
  WorkerPool pool(Options(1, 0, "never-ready"), nullptr);
  const Status s = pool.Start();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInternal);
  EXPECT_NE(s.message().find("did not become ready"), std::string::npos) << s.message();
}

TEST(WorkerPoolTest, BeyondWorkersPlusQueueAJobIsRefusedAndAQueuedOneCanBeCancelled) {
  WorkerPool pool(Options(1, 1), nullptr);
  ASSERT_TRUE(pool.Start().ok());
  EXPECT_EQ(pool.capacity(), 2);
  std::future<Answer> running, queued, refused;
  ASSERT_EQ(pool.Submit(MakeJob(1, "sleep:400", &running)), WorkerPool::Admit::kAccepted);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // job 1 on the worker
  ASSERT_EQ(pool.Submit(MakeJob(2, "echo:late", &queued)), WorkerPool::Admit::kAccepted);
  EXPECT_TRUE(pool.Full());
  EXPECT_EQ(pool.Submit(MakeJob(3, "echo:x", &refused)), WorkerPool::Admit::kFull);
  pool.Cancel(2);
  const Answer c = Wait(queued);
  EXPECT_EQ(c.reply.code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(Wait(running).reply.code(), 0);
}

TEST(WorkerPoolTest, AJobWhoseWorkerDiedBeforeAcceptingItIsRetriedOnce) {
  const std::string marker =
      ::testing::TempDir() + "/fake_worker_died_" + std::to_string(::getpid());
  std::remove(marker.c_str());
  WorkerPool pool(Options(1, 1), nullptr);
  ASSERT_TRUE(pool.Start().ok());
  const pid_t first = pool.worker_pids().at(0);
  std::future<Answer> a;
  ASSERT_EQ(pool.Submit(MakeJob(1, "die-first:" + marker, &a)), WorkerPool::Admit::kAccepted);
  const Answer x = Wait(a);
  EXPECT_EQ(x.reply.code(), 0) << x.reply.message();  // answered by the replacement
  EXPECT_NE(pool.worker_pids().at(0), first);
  std::remove(marker.c_str());
}

TEST(WorkerPoolTest, ADeathWhileRunningFailsOnlyThatJob) {
  WorkerPool pool(Options(1, 1), nullptr);
  ASSERT_TRUE(pool.Start().ok());
  std::future<Answer> dead, next;
  ASSERT_EQ(pool.Submit(MakeJob(1, "die", &dead)), WorkerPool::Admit::kAccepted);
  const Answer d = Wait(dead);
  EXPECT_EQ(d.reply.code(), grpc::StatusCode::INTERNAL);
  EXPECT_NE(d.reply.message().find("while handling this request"), std::string::npos)
      << d.reply.message();
  ASSERT_EQ(pool.Submit(MakeJob(2, "echo:alive", &next)), WorkerPool::Admit::kAccepted);
  EXPECT_EQ(Wait(next).reply.response(), "alive");
}

TEST(WorkerPoolTest, AHungWorkerIsKilledAfterItsBudgetAndTheMargin) {
  WorkerPool pool(Options(1, 1), nullptr);
  ASSERT_TRUE(pool.Start().ok());
  const pid_t first = pool.worker_pids().at(0);
  std::future<Answer> hung, next;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(pool.Submit(MakeJob(1, "hang", &hung, /*budget=*/0.2)), WorkerPool::Admit::kAccepted);
  const Answer h = Wait(hung);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(h.reply.code(), grpc::StatusCode::INTERNAL);
  EXPECT_NE(h.reply.message().find("hang margin"), std::string::npos) << h.reply.message();
  EXPECT_GE(waited, 0.2 + 0.5 - 0.05);  // budget plus margin, not sooner
  ASSERT_EQ(pool.Submit(MakeJob(2, "echo:next", &next)), WorkerPool::Admit::kAccepted);
  EXPECT_EQ(Wait(next).reply.response(), "next");
  EXPECT_NE(pool.worker_pids().at(0), first);
}

TEST(WorkerPoolTest, StopAnswersQueuedJobsAndRefusesNewOnes) {
  WorkerPool pool(Options(1, 2), nullptr);
  ASSERT_TRUE(pool.Start().ok());
  std::future<Answer> running, queued, after;
  ASSERT_EQ(pool.Submit(MakeJob(1, "sleep:300", &running)), WorkerPool::Admit::kAccepted);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(pool.Submit(MakeJob(2, "echo:queued", &queued)), WorkerPool::Admit::kAccepted);
  pool.Stop();
  EXPECT_EQ(Wait(queued).reply.code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(Wait(running).reply.code(), 0);  // running jobs finish
  EXPECT_EQ(pool.Submit(MakeJob(3, "echo:x", &after)), WorkerPool::Admit::kStopped);
}

}  // namespace
}  // namespace aquavis::service
