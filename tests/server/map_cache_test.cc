// A map sent once (issue 29): clouds named by digest, the NOT_FOUND answer and the client's
// resend, the byte bound, deltas, and the hostile forms of each, through the real server.
#include <gtest/gtest.h>

#include <string>

#include "aquavis/client/client.h"
#include "aquavis/client/replanning_session.h"
#include "aquavis/digest/sha256.h"
#include "aquavis/scenes/hard_scenes.h"
#include "aquavis/v1/eigen_conversions.h"
#include "aquavis/v1/metadata.h"
#include "server_process.h"
#include "server_test_util.h"

namespace aquavis::testing {
namespace {

// Pillars over a seabed as a 5 cm surface cloud (~30k points), the clouds by value.
v1::PlanRequest CloudRequest() {
  const BuiltinScene cloud = SurfaceCloudForm(*MakeBuiltinScene("seabed_pillars"), 0.05, 0.1);
  v1::PlanRequest req = PlanRequestFor(cloud);
  req.mutable_options()->set_time_budget(30);  // no time cut: the same plan under sanitizers
  return req;
}

// The answer without what differs between two runs of one plan (the stage times).
std::string Answer(v1::PlanResponse r) {
  r.clear_timings();
  return r.SerializeAsString();
}

struct Call {
  grpc::Status status;
  v1::PlanResponse response;
  std::string missing;  // the trailer
};

Call PlanCall(v1::PlannerService::Stub* stub, const v1::PlanRequest& req) {
  Call c;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  c.status = stub->Plan(&ctx, req, &c.response);
  const auto& t = ctx.GetServerTrailingMetadata();
  const auto it = t.find(v1::kMissingCloudsTrailer);
  if (it != t.end()) c.missing = std::string(it->second.data(), it->second.size());
  return c;
}

v1::PlanRequest WithDigests(v1::PlanRequest req) {
  v1::Scene* s = req.mutable_scene();
  s->set_obstacle_cloud_digest(digest::Sha256Bytes(s->obstacle_cloud().xyz()));
  s->set_feature_cloud_digest(digest::Sha256Bytes(s->feature_cloud().xyz()));
  return req;
}

v1::PlanRequest ByReference(v1::PlanRequest req) {
  req = WithDigests(std::move(req));
  req.mutable_scene()->clear_obstacle_cloud();
  req.mutable_scene()->clear_feature_cloud();
  return req;
}

double CacheMetric(const ServerProcess& s, const std::string& key) {
  return Metric(ParseMetrics(HttpGet(s.metrics_port(), "/metrics")), key);
}

TEST(MapCacheTest, ARequestByDigestAnswersWhatTheRequestWithTheMapDoesBitForBit) {
  ServerProcess server({"--workers", "2"});
  auto stub = server.Stub();
  const v1::PlanRequest by_value = CloudRequest();
  const Call plain = PlanCall(stub.get(), by_value);
  ASSERT_TRUE(plain.status.ok()) << plain.status.error_message();
  ASSERT_GT(plain.response.trajectory_size(), 0);
  const Call sent = PlanCall(stub.get(), WithDigests(by_value));  // kept by its worker
  ASSERT_TRUE(sent.status.ok()) << sent.status.error_message();
  EXPECT_EQ(sent.response.map().obstacle_cloud_digest(),
            digest::Sha256Bytes(by_value.scene().obstacle_cloud().xyz()));
  // Every call by reference is routed to the worker that holds the clouds, and answers the same.
  for (int i = 0; i < 4; ++i) {
    const Call ref = PlanCall(stub.get(), ByReference(by_value));
    ASSERT_TRUE(ref.status.ok()) << i << ": " << ref.status.error_message();
    EXPECT_EQ(Answer(ref.response), Answer(sent.response)) << i;
    v1::PlanResponse without_digest = ref.response;
    without_digest.mutable_map()->clear_obstacle_cloud_digest();
    EXPECT_EQ(Answer(without_digest), Answer(plain.response)) << i;
  }
  EXPECT_EQ(CacheMetric(server, "aquavis_map_cache_lookups_total{result=\"hit\"}"), 8);
  EXPECT_EQ(CacheMetric(server, "aquavis_map_cache_insertions_total"), 2);
  EXPECT_GT(CacheMetric(server, "aquavis_map_cache_bytes"), 0);
}

TEST(MapCacheTest, AMissIsAnsweredNotFoundNamingTheCloudsAndTheClientsResendSucceeds) {
  ServerProcess server;
  auto stub = server.Stub();
  const v1::PlanRequest by_value = CloudRequest();
  const Call miss = PlanCall(stub.get(), ByReference(by_value));
  EXPECT_EQ(miss.status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(miss.missing, "obstacle_cloud,feature_cloud");
  EXPECT_NE(miss.status.error_message().find("scene.obstacle_cloud_digest"), std::string::npos)
      << miss.status.error_message();
  EXPECT_EQ(CacheMetric(server, "aquavis_map_cache_lookups_total{result=\"miss\"}"), 2);

  grpc::Status st;
  client::ClientOptions options;
  options.servers = {server.address()};
  auto client = client::Client::Create(options, &st);
  ASSERT_TRUE(st.ok());
  const client::CloudsByDigest clouds{
      std::make_shared<const client::DigestedCloud>(by_value.scene().obstacle_cloud().xyz()),
      std::make_shared<const client::DigestedCloud>(by_value.scene().feature_cloud().xyz())};
  v1::PlanRequest light = by_value;
  light.mutable_scene()->clear_obstacle_cloud();
  light.mutable_scene()->clear_feature_cloud();
  v1::PlanResponse first, second;
  client::CallInfo info;
  ASSERT_TRUE(client->Plan(light, clouds, &first, std::nullopt, &info).ok());
  EXPECT_EQ(info.resent, "obstacle_cloud,feature_cloud");
  ASSERT_TRUE(client->Plan(light, clouds, &second, std::nullopt, &info).ok());
  EXPECT_EQ(info.resent, "");
  EXPECT_EQ(Answer(first), Answer(second));
  EXPECT_GT(first.trajectory_size(), 0);
}

// The bound is per worker (one worker here, so that both maps meet in one cache).
// The session: a map it has not sent goes with its bytes and digest at once (no NOT_FOUND round
// trip), an unchanged one by digest alone (the metrics count one hit per plan after the first).
TEST(MapCacheTest, ASessionSendsANewMapWithItsBytesAndAnUnchangedOneByDigest) {
  ServerProcess server({"--workers", "1"});
  grpc::Status st;
  client::ClientOptions options;
  options.servers = {server.address()};
  auto c = client::Client::Create(options, &st);
  ASSERT_TRUE(st.ok());
  const v1::PlanRequest full = CloudRequest();
  std::vector<Eigen::Vector3f> map;
  ASSERT_TRUE(v1::UnpackCloud(full.scene().obstacle_cloud().xyz(), &map));
  v1::PlanRequest base = full;
  base.mutable_scene()->clear_obstacle_cloud();
  base.mutable_scene()->clear_feature_cloud();
  client::ReplanningSession session(c.get(), base);
  const Eigen::Vector3d start = v1::ToEigen(full.start().position());
  const Eigen::Vector3d goal = v1::ToEigen(full.goal());
  for (int i = 0; i < 3; ++i) {
    v1::PlanResponse resp;
    client::CallInfo info;
    ASSERT_TRUE(
        session.Plan(start, Eigen::Quaterniond::Identity(), goal, map, nullptr, &resp, &info).ok());
    EXPECT_EQ(info.resent, "") << i;
    EXPECT_GT(resp.trajectory_size(), 0);
  }
  EXPECT_EQ(CacheMetric(server, "aquavis_map_cache_lookups_total{result=\"miss\"}"), 0);
  EXPECT_EQ(CacheMetric(server, "aquavis_map_cache_lookups_total{result=\"hit\"}"), 2);
  EXPECT_EQ(CacheMetric(server, "aquavis_map_cache_insertions_total"), 1);
}

TEST(MapCacheTest, EvictionKeepsEachWorkersCacheWithinItsByteBound) {
  const v1::PlanRequest a = CloudRequest();
  v1::PlanRequest b = a;  // another map: the same points, one more far away
  std::string xyz = b.scene().obstacle_cloud().xyz();
  xyz += v1::PackCloud({Eigen::Vector3f(40, 40, -5)});
  b.mutable_scene()->mutable_obstacle_cloud()->set_xyz(xyz);
  b.mutable_scene()->clear_feature_cloud();
  v1::PlanRequest a_only = a;
  a_only.mutable_scene()->clear_feature_cloud();
  double one_map = 0;
  {
    ServerProcess measure({"--workers", "1"});
    ASSERT_TRUE(PlanCall(measure.Stub().get(), WithDigests(a_only)).status.ok());
    one_map = CacheMetric(measure, "aquavis_map_cache_bytes");
  }
  ASSERT_GT(one_map, 12.0 * 20000);
  const long bound = static_cast<long>(1.5 * one_map);
  ServerProcess server({"--workers", "1", "--map-cache-bytes", std::to_string(bound)});
  auto stub = server.Stub();
  auto with_obstacle_digest = [](v1::PlanRequest r) {
    r.mutable_scene()->set_obstacle_cloud_digest(
        digest::Sha256Bytes(r.scene().obstacle_cloud().xyz()));
    return r;
  };
  auto by_ref = [&](v1::PlanRequest r) {
    r = with_obstacle_digest(std::move(r));
    r.mutable_scene()->clear_obstacle_cloud();
    return r;
  };
  ASSERT_TRUE(PlanCall(stub.get(), with_obstacle_digest(a_only)).status.ok());
  ASSERT_TRUE(PlanCall(stub.get(), by_ref(a_only)).status.ok());
  ASSERT_TRUE(PlanCall(stub.get(), with_obstacle_digest(b)).status.ok());  // evicts a
  EXPECT_EQ(PlanCall(stub.get(), by_ref(a_only)).status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_TRUE(PlanCall(stub.get(), by_ref(b)).status.ok());
  EXPECT_EQ(CacheMetric(server, "aquavis_map_cache_evictions_total"), 1);
  EXPECT_LE(CacheMetric(server, "aquavis_map_cache_bytes"), bound);
  // A map larger than the whole bound serves its own plan and is not kept.
  ServerProcess tiny({"--workers", "1", "--map-cache-bytes", "1000"});
  auto tiny_stub = tiny.Stub();
  EXPECT_TRUE(PlanCall(tiny_stub.get(), with_obstacle_digest(a_only)).status.ok());
  EXPECT_EQ(PlanCall(tiny_stub.get(), by_ref(a_only)).status.error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(CacheMetric(tiny, "aquavis_map_cache_bytes"), 0);
}

TEST(MapCacheTest, ADeltaAnswersWhatTheFullMapItDescribesDoes) {
  ServerProcess server;
  auto stub = server.Stub();
  v1::PlanRequest base = CloudRequest();
  base.mutable_scene()->clear_feature_cloud();  // features: the obstacle cloud, in any form
  const std::string base_xyz = base.scene().obstacle_cloud().xyz();
  const std::string base_digest = digest::Sha256Bytes(base_xyz);
  base.mutable_scene()->set_obstacle_cloud_digest(base_digest);
  ASSERT_TRUE(PlanCall(stub.get(), base).status.ok());
  // The delta: a box of the seabed removed, a new rock added beside the path.
  const Eigen::AlignedBox3d removed(Eigen::Vector3d(2, -3, -10), Eigen::Vector3d(4, 3, 10));
  std::vector<Eigen::Vector3f> added;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) added.emplace_back(5.0f + 0.05f * i, 2.5f + 0.05f * j, 0.0f);
  }
  std::vector<Eigen::Vector3f> base_points, full;
  ASSERT_TRUE(v1::UnpackCloud(base_xyz, &base_points));
  for (const Eigen::Vector3f& p : base_points) {
    if (!removed.contains(p.cast<double>())) full.push_back(p);
  }
  ASSERT_LT(full.size(), base_points.size());
  full.insert(full.end(), added.begin(), added.end());
  const std::string full_xyz = v1::PackCloud(full);

  v1::PlanRequest delta = base;
  v1::Scene* s = delta.mutable_scene();
  s->clear_obstacle_cloud();
  s->clear_obstacle_cloud_digest();
  v1::CloudDelta* d = s->mutable_obstacle_cloud_delta();
  d->set_base_digest(base_digest);
  *d->add_removed()->mutable_min() = v1::ToProto(removed.min());
  *d->mutable_removed(0)->mutable_max() = v1::ToProto(removed.max());
  d->mutable_added()->set_xyz(v1::PackCloud(added));
  const Call by_delta = PlanCall(stub.get(), delta);
  ASSERT_TRUE(by_delta.status.ok()) << by_delta.status.error_message();
  EXPECT_EQ(by_delta.response.map().obstacle_cloud_digest(), digest::Sha256Bytes(full_xyz));

  v1::PlanRequest whole = base;
  whole.mutable_scene()->mutable_obstacle_cloud()->set_xyz(full_xyz);
  whole.mutable_scene()->clear_obstacle_cloud_digest();
  const Call by_value = PlanCall(stub.get(), whole);
  ASSERT_TRUE(by_value.status.ok());
  v1::PlanResponse delta_answer = by_delta.response;
  delta_answer.mutable_map()->clear_obstacle_cloud_digest();
  EXPECT_EQ(Answer(delta_answer), Answer(by_value.response));
  // The result is kept under its digest: the next call names it.
  v1::PlanRequest next = base;
  next.mutable_scene()->clear_obstacle_cloud();
  next.mutable_scene()->set_obstacle_cloud_digest(digest::Sha256Bytes(full_xyz));
  const Call by_ref = PlanCall(stub.get(), next);
  ASSERT_TRUE(by_ref.status.ok()) << by_ref.status.error_message();
  EXPECT_EQ(Answer(by_ref.response), Answer(by_delta.response));
  // A delta whose expected digest is wrong is refused, naming the field.
  s->set_obstacle_cloud_digest(base_digest);
  const Call wrong = PlanCall(stub.get(), delta);
  EXPECT_EQ(wrong.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(wrong.status.error_message().rfind("scene.obstacle_cloud_digest: ", 0), 0u)
      << wrong.status.error_message();
}

TEST(MapCacheTest, HostileReferencesGetAClearErrorNamingTheField) {
  ServerProcess server;
  auto stub = server.Stub();
  const v1::PlanRequest good = CloudRequest();
  struct Case {
    const char* what;
    std::function<void(v1::Scene*)> spoil;
    grpc::StatusCode code;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"a digest that is not the bytes'",
       [](v1::Scene* s) { s->set_obstacle_cloud_digest(std::string(32, 'x')); },
       grpc::StatusCode::INVALID_ARGUMENT, "scene.obstacle_cloud_digest: is not the SHA-256"},
      {"a digest of 5 bytes", [](v1::Scene* s) { s->set_feature_cloud_digest("abcde"); },
       grpc::StatusCode::INVALID_ARGUMENT, "scene.feature_cloud_digest: must be a SHA-256"},
      {"a delta beside the cloud",
       [](v1::Scene* s) {
         s->mutable_obstacle_cloud_delta()->set_base_digest(std::string(32, 'b'));
       },
       grpc::StatusCode::INVALID_ARGUMENT, "scene.obstacle_cloud: must be empty"},
      {"a removed box inside out",
       [](v1::Scene* s) {
         s->clear_obstacle_cloud();
         auto* d = s->mutable_obstacle_cloud_delta();
         d->set_base_digest(std::string(32, 'b'));
         d->add_removed()->mutable_min()->set_x(1);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "scene.obstacle_cloud_delta.removed[0].max: must be"},
      {"a delta of a base nobody holds",
       [](v1::Scene* s) {
         s->clear_obstacle_cloud();
         s->mutable_obstacle_cloud_delta()->set_base_digest(std::string(32, 'b'));
       },
       grpc::StatusCode::NOT_FOUND, "scene."},
      {"added points of a partial float",
       [](v1::Scene* s) {
         s->clear_obstacle_cloud();
         auto* d = s->mutable_obstacle_cloud_delta();
         d->set_base_digest(std::string(32, 'b'));
         d->mutable_added()->set_xyz("12345");
       },
       grpc::StatusCode::INVALID_ARGUMENT, "scene.obstacle_cloud_delta.added.xyz: byte length"},
  };
  for (const Case& c : cases) {
    v1::PlanRequest req = good;
    c.spoil(req.mutable_scene());
    const Call r = PlanCall(stub.get(), req);
    EXPECT_EQ(r.status.error_code(), c.code) << c.what << ": " << r.status.error_message();
    EXPECT_EQ(r.status.error_message().rfind(c.field, 0), 0u)
        << c.what << ": " << r.status.error_message();
  }
  // A cloud named by digest is held to --max-voxels at the voxel size of the call that names it
  // (the front end never saw its points): a finer voxel_size than the upload's is refused.
  ServerProcess strict({"--workers", "1", "--max-voxels", "1000", "--max-points", "6000"});
  auto strict_stub = strict.Stub();
  std::vector<Eigen::Vector3f> rock;
  for (int i = 0; i < 5000; ++i) {
    rock.emplace_back(6.0f + 0.01f * (i % 50), 3.0f + 0.01f * ((i / 50) % 10), 0.1f * (i / 500));
  }
  v1::PlanRequest upload = PlanRequestFor(*MakeBuiltinScene("open_water"));
  upload.mutable_scene()->mutable_obstacle_cloud()->set_xyz(v1::PackCloud(rock));
  upload.mutable_scene()->set_obstacle_cloud_digest(digest::Sha256Bytes(v1::PackCloud(rock)));
  const Call up = PlanCall(strict_stub.get(), upload);
  ASSERT_TRUE(up.status.ok()) << up.status.error_message();
  v1::PlanRequest finer = upload;
  finer.mutable_scene()->clear_obstacle_cloud();
  finer.mutable_scene()->set_voxel_size(0.001);
  const Call f = PlanCall(strict_stub.get(), finer);
  EXPECT_EQ(f.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << f.status.error_message();
  EXPECT_NE(f.status.error_message().find("--max-voxels"), std::string::npos);
  // A delta whose request is within --max-points but whose result is not: refused, naming it.
  v1::PlanRequest grow = upload;
  grow.mutable_scene()->clear_obstacle_cloud();
  grow.mutable_scene()->clear_obstacle_cloud_digest();
  auto* d = grow.mutable_scene()->mutable_obstacle_cloud_delta();
  d->set_base_digest(digest::Sha256Bytes(v1::PackCloud(rock)));
  d->mutable_added()->set_xyz(v1::PackCloud(std::vector<Eigen::Vector3f>(2000, {6, 3, 2})));
  const Call g = PlanCall(strict_stub.get(), grow);
  EXPECT_EQ(g.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << g.status.error_message();
  EXPECT_EQ(g.status.error_message().rfind("scene.obstacle_cloud_delta: the cloud it describes has "
                                           "7000 points",
                                           0),
            0u)
      << g.status.error_message();
  // The empty cloud's digest names no cloud to fetch: it plans with no cloud.
  v1::PlanRequest empty = PlanRequestFor(*MakeBuiltinScene("pillars"));
  empty.mutable_scene()->clear_obstacle_cloud();
  empty.mutable_scene()->set_obstacle_cloud_digest(digest::Sha256Bytes(""));
  const Call e = PlanCall(stub.get(), empty);
  EXPECT_TRUE(e.status.ok()) << e.status.error_message();
}

}  // namespace
}  // namespace aquavis::testing
