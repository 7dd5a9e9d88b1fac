#include "optimization/clearance_constraints.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "optimization/soft_min.h"
#include "so3.h"

namespace aquavis::internal {
namespace {
constexpr std::size_t kMaxContacts = 16;  // nearest obstacles per segment in the soft minimum
// Floor of cos(theta / 2) in the sweep bound's slope (theta near pi: the bound is r, its slope
// finite).
constexpr double kMinSweepRoot = 1e-3;
}  // namespace

ClearanceConstraints::ClearanceConstraints(const CollisionWorld& world,
                                           const Eigen::Vector3d& body_size,
                                           const ClearanceOptions& options)
    : world_(&world),
      body_size_(body_size),
      options_(options),
      cap_(options.d_safe + options.margin),
      sweep_radius_(0.5 * body_size.norm()) {}

void ClearanceConstraints::Update(const double* x, int m,
                                  const std::function<TrajectoryStates()>& decode) const {
  if (static_cast<int>(cached_x_.size()) == m &&
      std::memcmp(cached_x_.data(), x, m * sizeof(double)) == 0) {
    return;
  }
  cached_x_.assign(x, x + m);
  Compute(decode());
}

void ClearanceConstraints::Compute(const TrajectoryStates& s) const {
  const int segments = s.size() - 1;
  contacts_.assign(segments, {});
  clearance_.assign(segments, cap_);
  weight_.assign(segments, {});
  sweep_.assign(segments, 0.0);
  sweep_slope_.assign(segments, 0.0);
  sweep_axis_.assign(segments, Eigen::Vector3d::Zero());
  cap_weight_.assign(segments, 1.0);
  DistanceQuery q;
  q.all_within_reach = true;
  q.max_contacts = kMaxContacts;
  q.exact_split = true;
  // At the default band of 10 temperatures a dropped contact would weigh under exp(-10) =
  // 4.5e-5 in the soft minimum, so 16 of them move its value by under beta log(1 + 16 exp(-10))
  // = 1.5e-5 m, a tenth of Ipopt's constraint tolerance.
  q.band = options_.band * options_.temperature;
  for (int k = 0; k < segments; ++k) {
    // The motion between the states rotates; its clearance is at least sd(L_k) - delta_k.
    const Eigen::Matrix3d mm = s.r[k].transpose() * s.r[k + 1];
    const double chord = std::max(0.0, 6.0 - 2.0 * mm.trace());
    const double root = std::sqrt(std::max(kMinSweepRoot, 1.0 - chord / 8.0));
    sweep_[k] = sweep_radius_ * (1.0 - root);
    sweep_slope_[k] = sweep_radius_ / (16.0 * root);
    sweep_axis_[k] = Vee(mm - mm.transpose());
    q.reach = cap_ + sweep_[k];
    DistanceResult r = world_->SweptDistance(body_size_, s.PoseOf(k), s.PoseOf(k + 1), q);
    // Soft minimum over the contacts and the cap: smooth where the nearest obstacle changes, and
    // never above the true minimum, so satisfying it satisfies the hard clearance. The cap moves
    // with delta_k so that open water stays at c_k = cap.
    std::vector<double> d = {cap_ + sweep_[k]};
    for (const ObstacleDistance& c : r.contacts) d.push_back(c.distance);
    std::vector<double> w;
    clearance_[k] = SoftMin(d, options_.temperature, &w) - sweep_[k];
    cap_weight_[k] = w[0];
    weight_[k].assign(w.begin() + 1, w.end());
    contacts_[k] = std::move(r.contacts);
  }
}

Vector12 ClearanceConstraints::ContactGradient(const TrajectoryStates& s, int k,
                                               const ObstacleDistance& c) {
  // sd's gradient is alpha n at state k and (1 - alpha) n at state k + 1, the rotation parts
  // from the hull's support points on the body (collision_world.h).
  Vector12 g;
  for (int side = 0; side < 2; ++side) {
    const int i = k + side;
    const double share = side == 0 ? c.alpha : 1.0 - c.alpha;
    const Eigen::Vector3d on_body = side == 0 ? c.witness_a : c.witness_b;
    const Eigen::Vector3d b = s.r[i].transpose() * (on_body - s.p[i]);
    g.segment<3>(Eigen::Index{6} * side) = share * c.normal;
    g.segment<3>(Eigen::Index{6} * side + 3) = share * b.cross(s.r[i].transpose() * c.normal);
  }
  return g;
}

Vector12 ClearanceConstraints::Gradient(const TrajectoryStates& s, int k) const {
  Vector12 g = Vector12::Zero();
  for (std::size_t j = 0; j < contacts_[k].size(); ++j) {
    g += weight_[k][j] * ContactGradient(s, k, contacts_[k][j]);
  }
  // - (1 - cap weight) d delta / d chord * d chord / d d_i, with d chord / d d_k = -2 v and
  // d chord / d d_{k+1} = 2 v (as in the rotation cost).
  const Eigen::Vector3d sweep = 2.0 * (1.0 - cap_weight_[k]) * sweep_slope_[k] * sweep_axis_[k];
  g.segment<3>(3) += sweep;
  g.segment<3>(9) -= sweep;
  return g;
}

void ClearanceConstraints::AddCurvature(const TrajectoryStates& s, int k, double mult,
                                        Block12* h) const {
  if (!(mult > 0) || contacts_[k].empty()) return;
  Block12 hc = Block12::Zero();
  Vector12 mean = Vector12::Zero();
  for (std::size_t j = 0; j < contacts_[k].size(); ++j) {
    const Vector12 g = ContactGradient(s, k, contacts_[k][j]);
    const double wj = weight_[k][j];
    hc += wj * g * g.transpose();
    mean += wj * g;
  }
  hc -= mean * mean.transpose();
  *h += (mult / options_.temperature) * hc;
}

}  // namespace aquavis::internal
