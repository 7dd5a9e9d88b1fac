#include "aquavis/client/replanning_session.h"

#include "aquavis/v1/eigen_conversions.h"

namespace aquavis::client {

ReplanningSession::ReplanningSession(Client* client, v1::PlanRequest base)
    : client_(client), base_(std::move(base)) {
  memory_ = base_.memory();
}

v1::PlanRequest ReplanningSession::Request(const Eigen::Vector3d& position,
                                           const Eigen::Quaterniond& orientation,
                                           const Eigen::Vector3d& goal,
                                           const std::vector<Eigen::Vector3f>& obstacles,
                                           const std::vector<Eigen::Vector3f>* features) const {
  v1::PlanRequest req = base_;
  *req.mutable_start() = v1::ToProto(position, orientation);
  *req.mutable_goal() = v1::ToProto(goal);
  req.mutable_scene()->mutable_obstacle_cloud()->set_xyz(v1::PackCloud(obstacles));
  if (features != nullptr) {
    req.mutable_scene()->mutable_feature_cloud()->set_xyz(v1::PackCloud(*features));
  } else {
    req.mutable_scene()->clear_feature_cloud();
  }
  *req.mutable_memory() = memory_;
  if (observations_.scans_size() > 0 || !observations_.free_points().xyz().empty()) {
    *req.mutable_scene()->mutable_observations() = observations_;
  }
  return req;
}

grpc::Status ReplanningSession::Plan(const Eigen::Vector3d& position,
                                     const Eigen::Quaterniond& orientation,
                                     const Eigen::Vector3d& goal,
                                     const std::vector<Eigen::Vector3f>& obstacles,
                                     const std::vector<Eigen::Vector3f>* features,
                                     v1::PlanResponse* response, CallInfo* info) {
  const v1::PlanRequest req = Request(position, orientation, goal, obstacles, features);
  grpc::Status st = client_->Plan(req, response, std::nullopt, info);
  ++plans_;
  if (st.ok()) memory_ = response->memory();
  return st;
}

}  // namespace aquavis::client
