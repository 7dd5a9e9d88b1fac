// Bounded cost per request, end to end: the hostile mesh (many triangles in a few MB) is
// refused before it reaches a worker, naming the limit; with --worker-memory-limit, a request that
// passes the front end's limits but needs more memory than a worker may hold fails alone with
// RESOURCE_EXHAUSTED, and the same worker serves the next call.
#include <gtest/gtest.h>

#include <random>

#include "aquavis/convert/convert.h"
#include "server_process.h"

namespace aquavis::testing {
namespace {

namespace v1 = aquavis::v1;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif

grpc::Status Plan(const ServerProcess& server, const v1::PlanRequest& req) {
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  v1::PlanResponse resp;
  return stub->Plan(&ctx, req, &resp);
}

TEST(LimitsTest, AMeshOverTheTriangleLimitIsRefusedBeforeAWorkerSeesIt) {
  ServerProcess server({"--workers", "1", "--max-triangles", "50000"});
  v1::PlanRequest req = PlanRequestFor(OpenWaterScene());
  v1::Obstacle* mesh = req.mutable_scene()->add_obstacles();
  mesh->set_type(v1::Obstacle::MESH);
  for (int i = 0; i < 50003; ++i) {
    v1::Vector3* v = mesh->add_vertices();
    v->set_x(0.001 * i);
    v->set_y(i % 2);
    v->set_z(-40);
  }
  for (int i = 0; i < 50001; ++i) {
    for (int k = 0; k < 3; ++k) mesh->add_triangles(i + k);
  }
  const grpc::Status st = Plan(server, req);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(st.error_message(),
            "scene.obstacles: 50001 mesh triangles, more than the server's limit of 50000 "
            "(--max-triangles)");
  EXPECT_EQ(MetricNow(server, "aquavis_rejected_requests_total{reason=\"too_large\"}"), 1);
  EXPECT_EQ(MetricNow(server, "aquavis_queue_wait_seconds_count"), 0);  // no worker took it
}

TEST(LimitsTest, ARequestOverTheWorkerMemoryLimitFailsAlone) {
  if (kAddressSanitizer) {
    GTEST_SKIP() << "AddressSanitizer's shadow memory counts against RLIMIT_DATA, so the server "
                    "does not apply --worker-memory-limit in this build";
  }
  ServerProcess server(
      {"--workers", "1", "--worker-memory-limit", "300000000", "--max-voxels", "100000000"});
  const std::vector<pid_t> before = server.Workers();
  // 1.5 M scattered points at 1 cm voxels: as many separate collision objects, well over 300 MB.
  v1::PlanRequest req = PlanRequestFor(OpenWaterScene());
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-60, 60);
  PointCloud cloud;
  for (int i = 0; i < 1500000; ++i) cloud.emplace_back(u(rng), u(rng), u(rng) - 100);
  req.mutable_scene()->mutable_obstacle_cloud()->set_xyz(convert::EncodeCloud(cloud));
  req.mutable_scene()->set_voxel_size(0.01);
  const grpc::Status st = Plan(server, req);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  EXPECT_NE(st.error_message().find("--worker-memory-limit"), std::string::npos)
      << st.error_message();
  const grpc::Status next = Plan(server, PlanRequestFor(OpenWaterScene()));
  EXPECT_TRUE(next.ok()) << next.error_message();
  EXPECT_EQ(server.Workers(), before);  // failed alone: the worker lived on
}

}  // namespace
}  // namespace aquavis::testing
