// Plans a 10 m straight run past one pillar through an installed aquavis-server, using only the
// installed client package: client_consumer HOST:PORT
#include <aquavis/client/client.h>
#include <aquavis/v1/eigen_conversions.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  aquavis::client::ClientOptions options;
  options.servers = {argv[1]};
  grpc::Status error;
  auto client = aquavis::client::Client::Create(options, &error);
  if (!client) {
    std::fprintf(stderr, "%s\n", error.error_message().c_str());
    return 1;
  }
  aquavis::v1::PlanRequest req;
  *req.mutable_start() =
      aquavis::v1::ToProto(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  *req.mutable_goal() = aquavis::v1::ToProto(Eigen::Vector3d(10, 0, 0));
  aquavis::v1::Obstacle* pillar = req.mutable_scene()->add_obstacles();
  pillar->set_type(aquavis::v1::Obstacle::CYLINDER);
  pillar->set_radius(0.4);
  pillar->set_length(4);
  *pillar->mutable_pose() =
      aquavis::v1::ToProto(Eigen::Vector3d(5, 1.5, 0), Eigen::Quaterniond::Identity());
  aquavis::v1::PlanResponse resp;
  const grpc::Status st = client->Plan(req, &resp);
  if (!st.ok()) {
    std::fprintf(stderr, "%d %s\n", st.error_code(), st.error_message().c_str());
    return 1;
  }
  const aquavis::client::Plan plan = aquavis::client::Client::Decode(resp);
  std::printf("client consumer: %s, %zu waypoints, length %.2f m\n", plan.outcome.c_str(),
              plan.waypoints.size(), plan.path_length);
  return plan.safe ? 0 : 1;
}
