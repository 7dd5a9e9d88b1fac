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
  grpc::Status st;
  if (maps_by_digest_) {
    // The bytes are compared before hashing: an unchanged map costs a memcmp, not a SHA-256.
    // A changed one goes with its bytes at once (no server can hold it yet).
    bool changed = false;
    if (!obstacles_ || !obstacles_->Same(obstacles)) {
      obstacles_ = DigestedCloud::FromPoints(obstacles);
      changed = true;
    }
    if (features == nullptr) {
      features_.reset();
    } else if (!features_ || !features_->Same(*features)) {
      features_ = DigestedCloud::FromPoints(*features);
      changed = true;
    }
    const std::vector<Eigen::Vector3f> none;
    v1::PlanRequest req = Request(position, orientation, goal, none, nullptr);
    req.mutable_scene()->clear_obstacle_cloud();
    st = client_->Plan(req, {obstacles_, features_, changed}, response, std::nullopt, info);
  } else {
    const v1::PlanRequest req = Request(position, orientation, goal, obstacles, features);
    st = client_->Plan(req, response, std::nullopt, info);
  }
  ++plans_;
  if (st.ok()) memory_ = response->memory();
  return st;
}

}  // namespace aquavis::client
