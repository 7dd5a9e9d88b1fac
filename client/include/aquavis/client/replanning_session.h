// The paper's planning cycle from the client side: the server is stateless, so the session keeps
// the objective memory each response returns and sends it with the next request, together with
// the fixed parts of the request (robot, weights, options) given once.
#pragma once

#include <Eigen/Geometry>
#include <utility>
#include <vector>

#include "aquavis/client/client.h"

namespace aquavis::client {

class ReplanningSession {
 public:
  /// `base` holds what stays fixed between plans (robot, weights, extraction, options, scene
  /// primitives); start, goal, clouds and memory are set per call. `client` must outlive this.
  ReplanningSession(Client* client, v1::PlanRequest base);

  /// Plans from the current pose to `goal` with the latest clouds (features: nullptr means "the
  /// obstacle cloud", the paper's setting). On OK the returned memory replaces the session's;
  /// on an error the memory is kept unchanged. `info`, when given, says which server answered.
  /// With maps_by_digest (the default) the clouds go by digest (Client::Plan with
  /// CloudsByDigest): hashed only when they change, sent only when the server asks.
  grpc::Status Plan(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                    const Eigen::Vector3d& goal, const std::vector<Eigen::Vector3f>& obstacles,
                    const std::vector<Eigen::Vector3f>* features, v1::PlanResponse* response,
                    CallInfo* info = nullptr);

  /// The request Plan() sends for these arguments (the base, the pose, goal, clouds and the
  /// session's memory), without sending it.
  v1::PlanRequest Request(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                          const Eigen::Vector3d& goal,
                          const std::vector<Eigen::Vector3f>& obstacles,
                          const std::vector<Eigen::Vector3f>* features) const;

  /// Where the sensor looked, sent as scene.observations with every following plan (empty:
  /// none; the response's `unknown` then stays unmeasured). Scans' point ranges refer to the
  /// obstacle cloud of the call they are sent with.
  void set_observations(v1::Observations observations) { observations_ = std::move(observations); }
  const v1::Observations& observations() const { return observations_; }

  /// Send clouds by digest (default true); false: every plan carries its clouds.
  void set_maps_by_digest(bool on) { maps_by_digest_ = on; }
  bool maps_by_digest() const { return maps_by_digest_; }

  const v1::ObjectiveMemory& memory() const { return memory_; }
  int plans() const { return plans_; }

 private:
  Client* client_;
  v1::PlanRequest base_;
  v1::ObjectiveMemory memory_;
  v1::Observations observations_;
  int plans_ = 0;
  bool maps_by_digest_ = true;
  std::shared_ptr<const DigestedCloud> obstacles_, features_;  // the last clouds sent
};

}  // namespace aquavis::client
