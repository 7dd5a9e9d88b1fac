// The translation library (proto/convert): defaults of absent fields, presets and overrides,
// cloud packing, budgets, and the responses.
#include "aquavis/convert/convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace aquavis::convert {
namespace {

v1::PlanRequest Minimal() {
  v1::PlanRequest r;
  r.mutable_start()->mutable_position()->set_x(0);
  r.mutable_goal()->set_x(5);
  return r;
}

TEST(ConvertTest, CloudsArePackedLittleEndianFloat32) {
  const PointCloud cloud = {{1.5f, -2.25f, 3.0f}, {1e-7f, 4e7f, -0.0f}};
  const std::string bytes = EncodeCloud(cloud);
  ASSERT_EQ(bytes.size(), 24u);
  float first;
  std::memcpy(&first, bytes.data(), 4);
  EXPECT_EQ(first, 1.5f);
  EXPECT_EQ(static_cast<unsigned char>(bytes[3]), 0x3f);  // 1.5f = 0x3fc00000, little-endian
  PointCloud back;
  ASSERT_TRUE(DecodeCloud("c", bytes, &back).ok());
  ASSERT_EQ(back.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(std::memcmp(back[i].data(), cloud[i].data(), 12), 0);
  const Status bad = DecodeCloud("scene.obstacle_cloud.xyz", std::string(25, '\0'), &back);
  EXPECT_EQ(bad.message(),
            "scene.obstacle_cloud.xyz: byte length 25 is not a multiple of 12 (packed float32 x, "
            "y, z)");
}

TEST(ConvertTest, AbsentFieldsTakeTheDocumentedDefaults) {
  Limits limits;
  limits.default_budget = 1.5;
  auto r = FromProto(Minimal(), limits);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const RobotModel aqua2 = RobotModel::Aqua2();
  EXPECT_EQ(r->request().robot.name, aqua2.name);
  EXPECT_EQ(r->request().robot.cameras.size(), 1u);
  EXPECT_EQ(r->request().robot.clearance, 0.6);
  EXPECT_EQ(r->request().optimizer.states, 30);
  EXPECT_EQ(r->request().planner.time_budget, 1.5);
  EXPECT_EQ(r->request().planner.seed, 1u);
  EXPECT_TRUE(r->request().planner.sampling_warm_start);
  EXPECT_TRUE(r->request().planner.sample_first_when_blocked);
  EXPECT_EQ(r->request().weights.v_w, 1.0);
  EXPECT_EQ(r->request().weights.o_w, 20.0);
  EXPECT_EQ(r->request().extraction.dbscan.eps, 0.2);
  EXPECT_EQ(r->request().extraction.dbscan.min_points, 5);
  EXPECT_EQ(r->request().memory_options.capacity, 15u);
  EXPECT_EQ(r->request().memory_options.merge_radius, 0.5);
  EXPECT_EQ(r->request().scene.voxel_size, 0.1);
  EXPECT_TRUE(r->request().start.orientation.isApprox(Eigen::Quaterniond::Identity()));
}

// PlanOptions.alignment: absent is the squared term, NORM the paper's, anything else refused by
// name.
TEST(ConvertTest, TheWarmStartChoicesMap) {
  v1::PlanRequest req = Minimal();
  req.mutable_options()->set_sample_first_when_blocked(false);
  req.mutable_options()->set_detours(false);
  const auto r = FromProto(req, Limits());
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->request().planner.sample_first_when_blocked);
  EXPECT_FALSE(r->request().planner.detours);
  EXPECT_TRUE(r->request().planner.sampling_warm_start);
}

TEST(ConvertTest, TheAlignmentFormMapsAndAnUnknownOneIsRefused) {
  EXPECT_EQ(FromProto(Minimal(), Limits())->request().optimizer.alignment, AlignmentForm::kSquared);
  v1::PlanRequest req = Minimal();
  req.mutable_options()->set_alignment(v1::PlanOptions::NORM);
  EXPECT_EQ(FromProto(req, Limits())->request().optimizer.alignment, AlignmentForm::kNorm);
  req.mutable_options()->set_alignment(static_cast<v1::PlanOptions::AlignmentForm>(7));
  const auto bad = FromProto(req, Limits());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "options.alignment: unknown value 7");
}

// Scene.interpretation: absent is every documented default; each field maps; a bad value is
// refused naming it; the map report goes out field by field.
TEST(ConvertTest, TheMapInterpretationMapsAndItsReportGoesOut) {
  const auto plain = FromProto(Minimal(), Limits());
  ASSERT_TRUE(plain.ok());
  const MapInterpretationOptions defaults;
  EXPECT_TRUE(plain->request().scene.interpretation.enabled);
  EXPECT_EQ(plain->request().scene.interpretation.isolated_min_points,
            defaults.isolated_min_points);
  EXPECT_FALSE(plain->request().scene.interpretation.hole_span.has_value());
  EXPECT_EQ(plain->request().scene.interpretation.noise_k, defaults.noise_k);
  v1::PlanRequest req = Minimal();
  v1::MapInterpretation* m = req.mutable_scene()->mutable_interpretation();
  m->set_enabled(false);
  m->set_isolated_min_points(5);
  m->set_isolated_radius(0.4);
  m->set_hole_span(0.9);
  m->set_noise_sigma(0.02);
  m->set_noise_k(2);
  m->set_edge_margin(0.3);
  m->set_spot_size(0.4);
  m->set_close_surfaces(false);
  const auto got = FromProto(req, Limits());
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  const MapInterpretationOptions& o = got->request().scene.interpretation;
  EXPECT_FALSE(o.enabled);
  EXPECT_EQ(o.isolated_min_points, 5);
  EXPECT_EQ(o.isolated_radius, 0.4);
  EXPECT_EQ(*o.hole_span, 0.9);
  EXPECT_EQ(o.noise_sigma, 0.02);
  EXPECT_EQ(o.noise_k, 2);
  EXPECT_EQ(o.edge_margin, 0.3);
  EXPECT_EQ(o.spot_size, 0.4);
  EXPECT_FALSE(o.close_surfaces);
  // Back to the wire and again: the same options.
  v1::Scene back;
  ToProto(got->request().scene, &back);
  EXPECT_EQ(back.interpretation().SerializeAsString(), m->SerializeAsString());
  m->set_noise_sigma(-1);
  const auto bad = FromProto(req, Limits());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message().rfind("scene.interpretation.noise_sigma: ", 0), 0u)
      << bad.status().message();
  MapReport r;
  r.interpreted = true;
  r.points_in = 10;
  r.points_isolated = 2;
  r.voxels_closed = 7;
  r.spacing = 0.05;
  r.margin = 0.02;
  r.voxels_rims = 5;
  r.rim_margin = 0.11;
  r.voxels_line_ends = 3;
  r.line_end_margin = 0.75;
  r.voxels_surface_closed = 13;
  v1::MapReport out;
  ToProto(r, &out);
  EXPECT_TRUE(out.interpreted());
  EXPECT_EQ(out.points_in(), 10u);
  EXPECT_EQ(out.points_isolated(), 2u);
  EXPECT_EQ(out.voxels_closed(), 7u);
  EXPECT_EQ(out.spacing(), 0.05);
  EXPECT_EQ(out.margin(), 0.02);
  EXPECT_EQ(out.voxels_rims(), 5u);
  EXPECT_EQ(out.rim_margin(), 0.11);
  EXPECT_EQ(out.voxels_line_ends(), 3u);
  EXPECT_EQ(out.line_end_margin(), 0.75);
  EXPECT_EQ(out.voxels_surface_closed(), 13u);
  m->set_noise_sigma(0);
  m->set_spot_size(2.5);
  const auto big = FromProto(req, Limits());
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.status().message().rfind("scene.interpretation.spot_size: ", 0), 0u)
      << big.status().message();
}

TEST(ConvertTest, ObservationsMapBothWaysAndTheirRangesAreThePlanners) {
  v1::PlanRequest req = Minimal();
  Scene scene;
  scene.obstacle_cloud = {Eigen::Vector3f(3, 2, 0), Eigen::Vector3f(3, 2.1f, 0),
                          Eigen::Vector3f(3, 2.2f, 0)};
  scene.feature_cloud = scene.obstacle_cloud;
  scene.observations.scans.push_back({Eigen::Vector3d(0, 0, 0), 0, 2});
  scene.observations.scans.push_back({Eigen::Vector3d(1, 0, 0), 2, 1});
  scene.observations.free_points = {Eigen::Vector3f(1, 1, 0)};
  scene.observations.voxel_size = 0.3;
  ToProto(scene, req.mutable_scene());
  ASSERT_EQ(req.scene().observations().scans_size(), 2);
  EXPECT_EQ(req.scene().observations().scans(1).first_point(), 2u);
  const auto got = FromProto(req, Limits());
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  const Observations& o = got->request().scene.observations;
  ASSERT_EQ(o.scans.size(), 2u);
  EXPECT_EQ(o.scans[1].origin, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(o.scans[1].first, 2u);
  EXPECT_EQ(o.scans[1].count, 1u);
  ASSERT_EQ(o.free_points.size(), 1u);
  EXPECT_EQ(o.free_points[0], Eigen::Vector3f(1, 1, 0));
  EXPECT_EQ(o.voxel_size, 0.3);
  // Free points count towards the point limit.
  Limits tight;
  tight.max_points = 7;  // 3 obstacle, 3 feature and 1 free point
  EXPECT_TRUE(FromProto(req, tight).ok());
  tight.max_points = 6;
  EXPECT_EQ(FromProto(req, tight).status().code(), StatusCode::kResourceExhausted);
  // A range past the cloud, named as the wire spells it.
  req.mutable_scene()->mutable_observations()->mutable_scans(1)->set_point_count(4);
  const auto bad = FromProto(req, Limits());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message().rfind("scene.observations.scans[1].count: ", 0), 0u)
      << bad.status().message();
  req.mutable_scene()->mutable_observations()->mutable_free_points()->set_xyz("abcde");
  EXPECT_EQ(
      FromProto(req, Limits()).status().message().rfind("scene.observations.free_points.xyz: ", 0),
      0u);
  // The report goes out as measured, and not at all when nothing was measured.
  UnknownSpaceReport u;
  v1::UnknownSpace none;
  ToProto(u, &none);
  EXPECT_FALSE(none.measured());
  EXPECT_EQ(none.segment_unknown_size(), 0);
  u.measured = true;
  u.cell = 0.2;
  u.segment_unknown = {0, 0.25, 1};
  u.worst_segment = 2;
  u.worst = 1;
  u.overall = 0.4;
  u.rays = 9;
  v1::UnknownSpace out;
  ToProto(u, &out);
  EXPECT_TRUE(out.measured());
  EXPECT_EQ(out.voxel_size(), 0.2);
  ASSERT_EQ(out.segment_unknown_size(), 3);
  EXPECT_EQ(out.segment_unknown(1), 0.25);
  EXPECT_EQ(out.worst_segment(), 2);
  EXPECT_EQ(out.overall(), 0.4);
  EXPECT_EQ(out.rays(), 9u);
}

TEST(ConvertTest, FeatureCloudDefaultsToTheObstacleCloud) {
  v1::PlanRequest in = Minimal();
  in.mutable_scene()->mutable_obstacle_cloud()->set_xyz(EncodeCloud({{3, 3, 3}, {3, 3, 3.05f}}));
  auto a = FromProto(in, {});
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->request().scene.feature_points().size(), 2u);
  // One map for both, shared rather than copied.
  EXPECT_EQ(a->request().scene.prepared_features, a->request().scene.prepared_obstacles);
  EXPECT_NE(a->request().scene.prepared_features, nullptr);
  in.mutable_scene()->mutable_feature_cloud();  // present and empty: no features
  auto b = FromProto(in, {});
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(b->request().scene.feature_points().empty());
  EXPECT_EQ(b->request().scene.obstacle_points().size(), 2u);
}

TEST(ConvertTest, PresetsTakeOverridesAndCustomRobotsTakeExactlyTheirCameras) {
  v1::PlanRequest in = Minimal();
  in.mutable_robot()->set_preset("aqua2_dual");
  in.mutable_robot()->set_clearance(0.8);
  auto dual = FromProto(in, {});
  ASSERT_TRUE(dual.ok());
  EXPECT_EQ(dual->request().robot.cameras.size(), 2u);
  EXPECT_EQ(dual->request().robot.clearance, 0.8);
  EXPECT_EQ(dual->request().robot.d_vis, 1.0);

  v1::PlanRequest custom = Minimal();
  v1::Camera* c = custom.mutable_robot()->add_cameras();
  c->set_name("down");
  c->set_hfov(1.2);
  c->mutable_extrinsic()->mutable_orientation()->set_w(std::sqrt(0.5));
  c->mutable_extrinsic()->mutable_orientation()->set_y(std::sqrt(0.5));
  auto r = FromProto(custom, {});
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->request().robot.cameras.size(), 1u);
  EXPECT_EQ(r->request().robot.cameras[0].name, "down");
  EXPECT_EQ(r->request().robot.cameras[0].hfov, 1.2);
  EXPECT_NEAR(r->request().robot.cameras[0].vfov, 1.5707963267948966, 1e-12);  // default
  EXPECT_NEAR((r->request().robot.cameras[0].extrinsic.linear() * Eigen::Vector3d::UnitX()).z(), -1,
              1e-9);

  // AquaNav mode needs no camera.
  v1::PlanRequest nav = Minimal();
  nav.mutable_robot()->set_preset("");
  nav.mutable_options()->set_aquanav_mode(true);
  EXPECT_TRUE(FromProto(nav, {}).ok());
}

TEST(ConvertTest, BudgetsAreCappedAndPointsLimited) {
  Limits limits;
  limits.max_budget = 5;
  limits.max_points = 3;
  v1::PlanRequest in = Minimal();
  in.mutable_options()->set_time_budget(100);
  auto r = FromProto(in, limits);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->request().planner.time_budget, 5);
  in.mutable_scene()->mutable_obstacle_cloud()->set_xyz(EncodeCloud({{9, 9, 9}, {9, 9, 9}}));
  in.mutable_scene()->mutable_feature_cloud()->set_xyz(EncodeCloud({{1, 1, 1}, {1, 1, 1}}));
  auto big = FromProto(in, limits);
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.status().code(), StatusCode::kResourceExhausted);
}

// A strip of `n` thin triangles far below the path (a mesh of any size for the limits).
void AddStrip(v1::Scene* scene, int n) {
  v1::Obstacle* o = scene->add_obstacles();
  o->set_type(v1::Obstacle::MESH);
  for (int i = 0; i <= n + 1; ++i) {
    v1::Vector3* v = o->add_vertices();
    v->set_x(0.01 * i);
    v->set_y(i % 2 == 0 ? 0.0 : 0.05);
    v->set_z(-50);
  }
  for (int i = 0; i < n; ++i) {
    o->add_triangles(i);
    o->add_triangles(i + 1);
    o->add_triangles(i + 2);
  }
}

TEST(ConvertTest, RequestsOverACostLimitAreRefusedBeforeAnyWorkNamingTheLimit) {
  Limits limits;
  limits.max_triangles = 100;
  limits.max_voxels = 1000;
  limits.max_objectives = 20;
  limits.max_trajectory_states = 50;
  v1::PlanRequest in = Minimal();
  AddStrip(in.mutable_scene(), 100);
  ASSERT_TRUE(FromProto(in, limits).ok());
  AddStrip(in.mutable_scene(), 1);
  auto r = FromProto(in, limits);
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(r.status().message(),
            "scene.obstacles: 101 mesh triangles, more than the server's limit of 100 "
            "(--max-triangles)");

  // 2,000 points spread over 20 m at 1 cm voxels may occupy 2,000 voxels; at 1 m, at most 3x21x3.
  v1::PlanRequest cloud = Minimal();
  PointCloud pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(0.01f * i, 0.f, -3.f);
  cloud.mutable_scene()->mutable_obstacle_cloud()->set_xyz(EncodeCloud(pts));
  cloud.mutable_scene()->set_voxel_size(0.01);
  r = FromProto(cloud, limits);
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(r.status().message().find("scene.obstacle_cloud: up to 2000 occupied voxels"),
            std::string::npos)
      << r.status().message();
  cloud.mutable_scene()->set_voxel_size(1.0);
  EXPECT_TRUE(FromProto(cloud, limits).ok());

  v1::PlanRequest objectives = Minimal();
  objectives.mutable_extraction()->set_memory_capacity(15);
  for (int i = 0; i < 6; ++i) objectives.add_user_objectives()->set_z(1);
  r = FromProto(objectives, limits);
  EXPECT_EQ(r.status().message(),
            "memory_capacity + user_objectives: up to 21 objectives, more than the server's limit "
            "of 20 (--max-objectives)");

  v1::EvaluateTrajectoryRequest eval;
  for (int i = 0; i < 51; ++i) eval.add_trajectory()->mutable_position()->set_x(0.1 * i);
  auto e = FromProto(eval, limits);
  EXPECT_EQ(e.status().code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(e.status().message(), "trajectory: 51 states, more than the server's limit of 50");
}

TEST(ConvertTest, PlanResultsMapToResponsesAndCodes) {
  PlanResult res;
  res.outcome = PlanOutcome::kConvergedAfterRetry;
  res.initialization = "rrt_connect";
  res.trajectory = {Pose::FromXyzRpy(0, 0, 0, 0, 0, 0), Pose::FromXyzRpy(1, 0, 0, 1.5, 0, 0)};
  res.timestamps = {0, 2.5};
  res.waypoints = {{{0, 0, 0}, 0}, {{1, 0, 0}, 1.5}};
  res.memory = {{{1, 2, 3}, 4, {}, {}}};
  res.metrics.m = 0.5;
  v1::PlanResponse out;
  ToProto(res, 2.0, &out);
  EXPECT_EQ(out.outcome(), v1::PlanResponse::CONVERGED_AFTER_RETRY);
  EXPECT_EQ(out.trajectory_size(), 2);
  EXPECT_EQ(out.trajectory(1).time(), 2.5);
  EXPECT_EQ(out.waypoints(1).roll(), 1.5);
  EXPECT_EQ(out.memory().objectives(0).stamp(), 4u);
  EXPECT_EQ(out.metrics().m(), 0.5);
  EXPECT_EQ(out.time_budget(), 2.0);
}

// Objective points and their normals travel in both directions: user objectives' sets beside
// their centres, the memory's in and out, and every range is the planner's under the proto's
// field names.
TEST(ConvertTest, ObjectivePointsAndNormalsTravelWithTheirObjectives) {
  v1::PlanRequest in = Minimal();
  for (int i = 0; i < 2; ++i) in.add_user_objectives()->set_x(1 + i);
  v1::ObjectivePointSet* first = in.add_user_objective_points();
  first->add_points()->set_x(1.1);
  first->add_points()->set_y(0.2);
  first->add_normals()->set_z(1);
  first->add_normals();            // zero: no normal there
  in.add_user_objective_points();  // the second: its centre alone
  v1::StoredObjective* stored = in.mutable_memory()->add_objectives();
  stored->set_stamp(3);
  stored->add_points()->set_x(4);
  stored->add_normals()->set_y(-1);
  const auto r = FromProto(in, Limits());
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->request().user_objectives.size(), 2u);
  EXPECT_EQ(r->request().user_objectives[0].centre, Eigen::Vector3d(1, 0, 0));
  ASSERT_EQ(r->request().user_objectives[0].points.size(), 2u);
  EXPECT_EQ(r->request().user_objectives[0].normals[0], Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(r->request().user_objectives[0].normals[1].isZero(0));
  EXPECT_TRUE(r->request().user_objectives[1].points.empty());
  ASSERT_EQ(r->request().memory.size(), 1u);
  EXPECT_EQ(r->request().memory[0].normals,
            std::vector<Eigen::Vector3d>{-Eigen::Vector3d::UnitY()});
  // Out again: the memory's normals and the response's point sets.
  PlanResult res;
  res.memory = r->request().memory;
  res.objective_points = r->request().user_objectives;
  v1::PlanResponse out;
  ToProto(res, 1.0, &out);
  EXPECT_EQ(out.memory().objectives(0).normals(0).y(), -1);
  EXPECT_EQ(out.objective_points(0).normals_size(), 2);
  EXPECT_EQ(out.objective_points(0).normals(0).z(), 1);

  v1::PlanRequest bad = in;
  bad.mutable_user_objective_points()->RemoveLast();
  EXPECT_EQ(FromProto(bad, Limits()).status().message(),
            "user_objective_points: has 1 sets for 2 user_objectives (empty or one each)");
  bad = in;
  bad.mutable_user_objective_points(0)->mutable_normals(1)->set_x(2);
  EXPECT_EQ(FromProto(bad, Limits()).status().message(),
            "user_objective_points[0].normals[1]: must be a unit vector or zero (no normal), got "
            "length 2");
  bad = in;
  bad.mutable_user_objective_points(0)->add_normals();
  EXPECT_EQ(FromProto(bad, Limits()).status().message(),
            "user_objective_points[0].normals: has 3 normals for 2 points (empty or one each)");
  bad = in;
  for (int k = 0; k < 300; ++k) bad.mutable_user_objective_points(1)->add_points();
  EXPECT_EQ(FromProto(bad, Limits()).status().message(),
            "user_objective_points[1].points: holds 300 points, more than 256");
  bad = in;
  bad.mutable_memory()->mutable_objectives(0)->add_normals();
  EXPECT_EQ(FromProto(bad, Limits()).status().message(),
            "memory.objectives[0].normals: has 2 normals for 1 points (empty or one each)");
}

// The proto's one conversion is the one check: FromProto validates once (the request's fields and
// its clouds), and what it returns is planned as it is.
TEST(ConvertTest, APlanRequestIsValidatedOnceByItsConversion) {
  Scene scene;
  for (int i = 0; i < 200; ++i) scene.obstacle_cloud.emplace_back(0.05f * float(i), 3.0f, 0.0f);
  const v1::PlanRequest in = ToPlanRequest(Pose(), Eigen::Vector3d(5, 0, 0), scene);
  const std::uint64_t checks = ValidatedPlanRequest::ChecksMade();
  const std::uint64_t scans = ValidatedScene::ScansMade();
  const auto r = FromProto(in, Limits());
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(ValidatedPlanRequest::ChecksMade(), checks + 1);
  EXPECT_EQ(ValidatedScene::ScansMade(), scans + 1);
  EXPECT_TRUE(IsSafe(Planner::Plan(*r).outcome));
  EXPECT_EQ(ValidatedPlanRequest::ChecksMade(), checks + 1);
  EXPECT_EQ(ValidatedScene::ScansMade(), scans + 1);
}

// The service's outcome names (metric labels, logs) are the response enum's for every answer.
TEST(ConvertTest, OutcomeNamesAreTheResponseEnumsNames) {
  for (const PlanOutcome o : {PlanOutcome::kConverged, PlanOutcome::kConvergedAfterRetry,
                              PlanOutcome::kIterationLimitSafe, PlanOutcome::kTimeLimitSafe,
                              PlanOutcome::kNoSafeTrajectory}) {
    PlanResult res;
    res.outcome = o;
    v1::PlanResponse out;
    ToProto(res, 1.0, &out);
    EXPECT_EQ(OutcomeName(o), v1::PlanResponse::Outcome_Name(out.outcome())) << ToString(o);
  }
  EXPECT_EQ(OutcomeName(PlanOutcome::kStartInCollision), "START_IN_COLLISION");
}

}  // namespace
}  // namespace aquavis::convert
