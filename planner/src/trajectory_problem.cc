#include "aquavis/planner/trajectory_problem.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>

#include "so3.h"

namespace aquavis {
namespace {
constexpr double kLengthSmoothing = 1e-6;  // delta in l_i = sqrt(|d|^2 + delta^2), metres
// Pseudo-Huber smoothing of the visibility distances: sqrt(d^2 + h^2) is smooth where the
// projected point reaches the objective (d = 0), which the optimum often does.
constexpr double kVisibilitySmoothing = 0.1;
constexpr double kRotationBound = 2.0;    // |w| components, radians
constexpr double kInf = 2e19;             // beyond Ipopt's 1e19 "infinity"
constexpr std::size_t kMaxContacts = 16;  // nearest obstacles per segment in the soft minimum
// Floor of cos(theta / 2) in the sweep bound's slope (theta near pi: the bound is r, its slope
// finite).
constexpr double kMinSweepRoot = 1e-3;
// Soft minimum -tau log sum exp(-d_j / tau), computed from the smallest value for stability; fills
// `weight` with its gradient d smin / d d_j (non-negative, summing to one). Below min d_j by at
// most tau log(count).
double SoftMin(const std::vector<double>& d, double tau, std::vector<double>* weight) {
  const double lo = *std::min_element(d.begin(), d.end());
  weight->resize(d.size());
  double z = 0;
  for (std::size_t j = 0; j < d.size(); ++j) z += ((*weight)[j] = std::exp(-(d[j] - lo) / tau));
  for (double& w : *weight) w /= z;
  return lo - tau * std::log(z);
}

}  // namespace

using internal::Exp;
using internal::RightJacobian;
using internal::Vee;

struct TrajectoryProblem::Impl {
  RobotModel robot;
  const CollisionWorld* world;
  std::vector<Eigen::Vector3d> objectives;
  CostWeights w;
  OptimizerOptions opt;
  Pose start;
  Eigen::Vector3d goal;
  int n;
  bool penalty;
  double cap;
  std::vector<Eigen::Matrix3d> r_ref;
  std::vector<Eigen::Vector3d> p_ref;
  std::vector<Eigen::Vector3d> camera_points;  // q_c, body frame
  std::vector<int> jac_rows, jac_cols;
  // Gauss-Newton Hessian: per segment k, the 12 local variables (p_k, d_k, p_{k+1}, d_{k+1}) as
  // global indices (-1: fixed), and for each local pair its lower-triangle nonzero (or -1).
  std::vector<int> hess_rows, hess_cols;
  std::vector<std::array<int, 12>> seg_vars;
  std::vector<std::array<int, 144>> seg_nz;

  // Collision cache: the contacts of the last x seen.
  mutable std::vector<double> cached_x;
  mutable std::vector<std::vector<ObstacleDistance>> contacts;  // per segment, within reach
  mutable std::vector<double> clearance;                        // per segment, soft minimum
  mutable std::vector<std::vector<double>> weight;              // per contact, d g / d sd
  // Rotation sweep bound per segment (motion_clearance.h), with r = half the body diagonal:
  // delta = r (1 - sqrt(1 - chord / 8)), chord = |R_{k+1} - R_k|_F^2 = 8 sin^2(theta / 2).
  mutable std::vector<double> sweep;                // delta_k, metres
  mutable std::vector<double> sweep_slope;          // d delta_k / d chord_k
  mutable std::vector<Eigen::Vector3d> sweep_axis;  // vee(M - M^T), M = R_k^T R_{k+1}
  mutable std::vector<double> cap_weight;           // soft-min weight of the cap
  double sweep_radius = 0;

  int PosIdx(int i) const { return (i >= 1 && i <= n - 2) ? 3 * (i - 1) : -1; }
  int RotIdx(int i) const { return (i >= 1 && i <= n - 1) ? 3 * (n - 2) + 3 * (i - 1) : -1; }
  int SlackIdx(int k) const { return 3 * (n - 2) + 3 * (n - 1) + k; }
  int NumGeometric() const { return 3 * (n - 2) + 3 * (n - 1); }
  int NumVariables() const { return NumGeometric() + (penalty ? n - 1 : 0); }

  struct States {
    std::vector<Eigen::Vector3d> p;
    std::vector<Eigen::Matrix3d> r;
    std::vector<Eigen::Matrix3d> jr;  // right Jacobians of the increments
  };

  States Decode(const double* x) const {
    States s;
    s.p.resize(n);
    s.r.resize(n);
    s.jr.assign(n, Eigen::Matrix3d::Identity());
    for (int i = 0; i < n; ++i) {
      if (i == 0) {
        s.p[i] = start.position;
      } else if (i == n - 1) {
        s.p[i] = goal;
      } else {
        s.p[i] = Eigen::Vector3d(x[PosIdx(i)], x[PosIdx(i) + 1], x[PosIdx(i) + 2]);
      }
      if (i == 0) {
        s.r[i] = start.orientation.normalized().toRotationMatrix();
      } else {
        const Eigen::Vector3d wi(x[RotIdx(i)], x[RotIdx(i) + 1], x[RotIdx(i) + 2]);
        s.r[i] = r_ref[i] * Exp(wi);
        s.jr[i] = RightJacobian(wi);
      }
    }
    return s;
  }

  // Vis(s_i): the projected point of every camera (Eq. spec_vis) against every objective, with the
  // pseudo-Huber distances, their soft-minimum weights, and the soft minimum itself (Eq. gen_vis).
  struct VisibilityTerms {
    std::vector<Eigen::Vector3d> diff;  // projected point minus objective
    std::vector<double> dist;
    std::vector<int> camera;
    std::vector<double> weight;
    double value = 0;
  };
  void Visibility(const States& s, int i, VisibilityTerms* v) const {
    v->diff.clear();
    v->dist.clear();
    v->camera.clear();
    for (std::size_t ci = 0; ci < camera_points.size(); ++ci) {
      const Eigen::Vector3d f = s.p[i] + s.r[i] * camera_points[ci];
      for (const Eigen::Vector3d& o : objectives) {
        v->diff.push_back(f - o);
        v->dist.push_back(
            std::sqrt(v->diff.back().squaredNorm() + kVisibilitySmoothing * kVisibilitySmoothing));
        v->camera.push_back(static_cast<int>(ci));
      }
    }
    v->value = SoftMin(v->dist, opt.visibility_temperature, &v->weight);
  }

  static Pose PoseOf(const States& s, int i) {
    return Pose(s.p[i], Eigen::Quaterniond(s.r[i]).normalized());
  }

  void UpdateContacts(const double* x) const {
    const int m = NumGeometric();
    if (static_cast<int>(cached_x.size()) == m &&
        std::memcmp(cached_x.data(), x, m * sizeof(double)) == 0) {
      return;
    }
    cached_x.assign(x, x + m);
    const States s = Decode(x);
    contacts.assign(n - 1, {});
    clearance.assign(n - 1, cap);
    weight.assign(n - 1, {});
    sweep.assign(n - 1, 0.0);
    sweep_slope.assign(n - 1, 0.0);
    sweep_axis.assign(n - 1, Eigen::Vector3d::Zero());
    cap_weight.assign(n - 1, 1.0);
    DistanceQuery q;
    q.all_within_reach = true;
    q.max_contacts = kMaxContacts;
    q.exact_split = true;
    const double beta = opt.collision_temperature;
    for (int k = 0; k + 1 < n; ++k) {
      // The motion between the states rotates; its clearance is at least sd(L_k) - delta_k.
      const Eigen::Matrix3d mm = s.r[k].transpose() * s.r[k + 1];
      const double chord = std::max(0.0, 6.0 - 2.0 * mm.trace());
      const double root = std::sqrt(std::max(kMinSweepRoot, 1.0 - chord / 8.0));
      sweep[k] = sweep_radius * (1.0 - root);
      sweep_slope[k] = sweep_radius / (16.0 * root);
      sweep_axis[k] = Vee(mm - mm.transpose());
      q.reach = cap + sweep[k];
      DistanceResult r = world->SweptDistance(robot.body_size, PoseOf(s, k), PoseOf(s, k + 1), q);
      // Soft minimum over the contacts and the cap: smooth where the nearest obstacle changes,
      // and never above the true minimum, so satisfying it satisfies the hard clearance. The cap
      // moves with delta_k so that open water stays at c_k = cap.
      std::vector<double> d = {cap + sweep[k]};
      for (const ObstacleDistance& c : r.contacts) d.push_back(c.distance);
      std::vector<double> w;
      clearance[k] = SoftMin(d, beta, &w) - sweep[k];
      cap_weight[k] = w[0];
      weight[k].assign(w.begin() + 1, w.end());
      contacts[k] = std::move(r.contacts);
    }
  }

  double Clearance(int k) const { return clearance[k]; }
};

TrajectoryProblem::TrajectoryProblem(const RobotModel& robot, const CollisionWorld& world,
                                     std::vector<Eigen::Vector3d> objectives,
                                     const CostWeights& weights, const OptimizerOptions& options,
                                     const Pose& start, const Eigen::Vector3d& goal)
    : impl_(std::make_unique<Impl>()), n_(options.states) {
  Impl& m = *impl_;
  m.robot = robot;
  m.world = &world;
  m.objectives = std::move(objectives);
  m.w = weights;
  m.opt = options;
  m.start = start;
  m.goal = goal;
  m.n = options.states;
  m.penalty = options.collision == CollisionForm::kPenalty;
  m.cap = robot.clearance + options.collision_margin;
  m.sweep_radius = 0.5 * robot.body_size.norm();
  for (const Camera& c : robot.cameras) {
    m.camera_points.push_back(c.extrinsic * Eigen::Vector3d(robot.d_vis, 0, 0));
  }
  SetReference([&] {
    Trajectory t;
    for (int i = 0; i < m.n; ++i) {
      const double s = double(i) / double(m.n - 1);
      t.push_back(Pose(start.position + s * (goal - start.position), start.orientation));
    }
    return t;
  }());
  for (int k = 0; k + 1 < m.n; ++k) {
    for (int i : {k, k + 1}) {
      if (m.PosIdx(i) >= 0) {
        for (int a = 0; a < 3; ++a) m.jac_rows.push_back(k), m.jac_cols.push_back(m.PosIdx(i) + a);
      }
      if (m.RotIdx(i) >= 0) {
        for (int a = 0; a < 3; ++a) m.jac_rows.push_back(k), m.jac_cols.push_back(m.RotIdx(i) + a);
      }
    }
    if (m.penalty) m.jac_rows.push_back(k), m.jac_cols.push_back(m.SlackIdx(k));
  }
  std::map<std::pair<int, int>, int> nz;
  for (int k = 0; k + 1 < m.n; ++k) {
    std::array<int, 12> v;
    for (int side = 0; side < 2; ++side) {
      for (int a = 0; a < 3; ++a) {
        v[6 * side + a] = m.PosIdx(k + side) >= 0 ? m.PosIdx(k + side) + a : -1;
        v[6 * side + 3 + a] = m.RotIdx(k + side) >= 0 ? m.RotIdx(k + side) + a : -1;
      }
    }
    std::array<int, 144> t;
    t.fill(-1);
    for (int a = 0; a < 12; ++a) {
      for (int b = 0; b < 12; ++b) {
        if (v[a] < 0 || v[b] < 0 || v[a] < v[b]) continue;
        auto it = nz.find({v[a], v[b]});
        if (it == nz.end()) {
          it = nz.emplace(std::make_pair(v[a], v[b]), static_cast<int>(m.hess_rows.size())).first;
          m.hess_rows.push_back(v[a]);
          m.hess_cols.push_back(v[b]);
        }
        t[12 * a + b] = it->second;
      }
    }
    m.seg_vars.push_back(v);
    m.seg_nz.push_back(t);
  }
}

TrajectoryProblem::~TrajectoryProblem() = default;

int TrajectoryProblem::num_variables() const { return impl_->NumVariables(); }
int TrajectoryProblem::jacobian_nonzeros() const {
  return static_cast<int>(impl_->jac_rows.size());
}

void TrajectoryProblem::SetReference(const Trajectory& initial) {
  Impl& m = *impl_;
  m.r_ref.resize(m.n);
  m.p_ref.resize(m.n);
  for (int i = 0; i < m.n; ++i) {
    m.r_ref[i] = initial[i].orientation.normalized().toRotationMatrix();
    m.p_ref[i] = initial[i].position;
  }
  m.cached_x.clear();
}

Eigen::VectorXd TrajectoryProblem::ReferencePoint() const {
  const Impl& m = *impl_;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.NumVariables());
  for (int i = 1; i <= m.n - 2; ++i) x.segment<3>(m.PosIdx(i)) = m.p_ref[i];
  if (m.penalty) {
    m.UpdateContacts(x.data());
    for (int k = 0; k + 1 < m.n; ++k) {
      x[m.SlackIdx(k)] = std::max(0.0, m.robot.clearance - m.Clearance(k));
    }
  }
  return x;
}

Trajectory TrajectoryProblem::ToTrajectory(const double* x) const {
  const Impl::States s = impl_->Decode(x);
  Trajectory t;
  for (int i = 0; i < n_; ++i) t.push_back(Impl::PoseOf(s, i));
  return t;
}

void TrajectoryProblem::Bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const {
  const Impl& m = *impl_;
  for (int j = 0; j < m.NumVariables(); ++j) {
    x_lo[j] = -kInf;
    x_hi[j] = kInf;
  }
  for (int i = 1; i <= m.n - 1; ++i) {
    for (int a = 0; a < 3; ++a) {
      x_lo[m.RotIdx(i) + a] = -kRotationBound;
      x_hi[m.RotIdx(i) + a] = kRotationBound;
    }
  }
  if (m.penalty) {
    for (int k = 0; k + 1 < m.n; ++k) x_lo[m.SlackIdx(k)] = 0.0;
  }
  for (int k = 0; k + 1 < m.n; ++k) {
    g_lo[k] = m.robot.clearance;
    g_hi[k] = kInf;
  }
}

double TrajectoryProblem::Cost(const double* x, double* grad) const {
  const Impl& m = *impl_;
  const int n = m.n;
  const Impl::States s = m.Decode(x);
  std::vector<Eigen::Vector3d> gp(n, Eigen::Vector3d::Zero()), gd(n, Eigen::Vector3d::Zero());
  double c = 0;

  // Segment vectors and smoothed lengths, shared by several terms.
  std::vector<Eigen::Vector3d> d(n - 1), u(n - 1);
  std::vector<double> len(n - 1);
  double av = 0;
  for (int i = 0; i + 1 < n; ++i) {
    d[i] = s.p[i + 1] - s.p[i];
    len[i] = std::sqrt(d[i].squaredNorm() + kLengthSmoothing * kLengthSmoothing);
    u[i] = d[i] / len[i];
    av += len[i];
  }
  av /= double(n - 1);

  for (int i = 0; i + 1 < n; ++i) {
    // Translation change.
    if (m.w.t_w > 0) {
      c += m.w.t_w * d[i].squaredNorm();
      gp[i + 1] += 2 * m.w.t_w * d[i];
      gp[i] -= 2 * m.w.t_w * d[i];
    }
    // Rotation change, chordal: |R_{i+1} - R_i|^2 = 6 - 2 tr(R_i^T R_{i+1}).
    if (m.w.r_w > 0) {
      const Eigen::Matrix3d mm = s.r[i].transpose() * s.r[i + 1];
      c += m.w.r_w * (6.0 - 2.0 * mm.trace());
      const Eigen::Vector3d v = Vee(mm - mm.transpose());
      gd[i] += -2.0 * m.w.r_w * v;
      gd[i + 1] += 2.0 * m.w.r_w * v;
    }
    // Waypoint uniformity (the av(S) terms of the gradient sum to zero).
    if (m.w.d_w > 0) {
      const double e = len[i] - av;
      c += m.w.d_w * e * e;
      gp[i + 1] += 2 * m.w.d_w * e * u[i];
      gp[i] -= 2 * m.w.d_w * e * u[i];
    }
  }

  // Alignment, Eq. spec_align squared.
  if (m.w.a_w > 0) {
    const Eigen::Vector3d b((av - m.opt.align_epsilon), 0, 0);
    double dc_dav = 0;
    for (int i = 0; i + 1 < n; ++i) {
      const Eigen::Vector3d r = s.p[i] + s.r[i] * b - s.p[i + 1];
      c += m.w.a_w * r.squaredNorm();
      const Eigen::Vector3d g = 2 * m.w.a_w * r;
      gp[i] += g;
      gp[i + 1] -= g;
      gd[i] += b.cross(s.r[i].transpose() * g);
      dc_dav += g.dot(s.r[i].col(0));
    }
    for (int j = 0; j + 1 < n; ++j) {
      const Eigen::Vector3d g = dc_dav / double(n - 1) * u[j];
      gp[j + 1] += g;
      gp[j] -= g;
    }
  }

  // Visibility: smooth minimum over cameras and objectives of the projected-point distance.
  if (m.w.v_w > 0 && !m.objectives.empty() && !m.camera_points.empty()) {
    Impl::VisibilityTerms v;
    for (int i = 1; i < n; ++i) {
      m.Visibility(s, i, &v);
      c += m.w.v_w * v.value;
      for (std::size_t j = 0; j < v.dist.size(); ++j) {
        const Eigen::Vector3d gf = m.w.v_w * v.weight[j] * v.diff[j] / v.dist[j];
        gp[i] += gf;
        gd[i] += m.camera_points[v.camera[j]].cross(s.r[i].transpose() * gf);
      }
    }
  }

  if (m.penalty) {
    for (int k = 0; k + 1 < n; ++k) c += m.w.o_w * x[m.SlackIdx(k)];
  }

  if (grad) {
    std::fill(grad, grad + m.NumVariables(), 0.0);
    for (int i = 0; i < n; ++i) {
      if (m.PosIdx(i) >= 0) {
        for (int a = 0; a < 3; ++a) grad[m.PosIdx(i) + a] = gp[i][a];
      }
      if (m.RotIdx(i) >= 0) {
        const Eigen::Vector3d gw = s.jr[i].transpose() * gd[i];
        for (int a = 0; a < 3; ++a) grad[m.RotIdx(i) + a] = gw[a];
      }
    }
    if (m.penalty) {
      for (int k = 0; k + 1 < n; ++k) grad[m.SlackIdx(k)] = m.w.o_w;
    }
  }
  return c;
}

void TrajectoryProblem::Constraints(const double* x, double* g) const {
  const Impl& m = *impl_;
  m.UpdateContacts(x);
  for (int k = 0; k + 1 < m.n; ++k) {
    g[k] = m.Clearance(k) + (m.penalty ? x[m.SlackIdx(k)] : 0.0);
  }
}

void TrajectoryProblem::JacobianStructure(int* rows, int* cols) const {
  std::copy(impl_->jac_rows.begin(), impl_->jac_rows.end(), rows);
  std::copy(impl_->jac_cols.begin(), impl_->jac_cols.end(), cols);
}

void TrajectoryProblem::JacobianValues(const double* x, double* values) const {
  const Impl& m = *impl_;
  m.UpdateContacts(x);
  const Impl::States s = m.Decode(x);
  int e = 0;
  for (int k = 0; k + 1 < m.n; ++k) {
    for (int side = 0; side < 2; ++side) {
      const int i = k + side;
      Eigen::Vector3d gp = Eigen::Vector3d::Zero(), gd = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < m.contacts[k].size(); ++j) {
        const ObstacleDistance& c = m.contacts[k][j];
        const double share = m.weight[k][j] * (side == 0 ? c.alpha : 1.0 - c.alpha);
        gp += share * c.normal;
        const Eigen::Vector3d on_body = side == 0 ? c.witness_a : c.witness_b;
        const Eigen::Vector3d b = s.r[i].transpose() * (on_body - s.p[i]);
        gd += share * b.cross(s.r[i].transpose() * c.normal);
      }
      // - (1 - cap weight) d delta / d chord * d chord / d d_i, d chord / d d_k = -2 v,
      // d chord / d d_{k+1} = 2 v (as in the rotation cost).
      gd += (side == 0 ? 2.0 : -2.0) * (1.0 - m.cap_weight[k]) * m.sweep_slope[k] * m.sweep_axis[k];
      if (m.PosIdx(i) >= 0) {
        for (int a = 0; a < 3; ++a) values[e++] = gp[a];
      }
      if (m.RotIdx(i) >= 0) {
        const Eigen::Vector3d gw = s.jr[i].transpose() * gd;
        for (int a = 0; a < 3; ++a) values[e++] = gw[a];
      }
    }
    if (m.penalty) values[e++] = 1.0;
  }
}

int TrajectoryProblem::hessian_nonzeros() const {
  return static_cast<int>(impl_->hess_rows.size());
}

void TrajectoryProblem::HessianStructure(int* rows, int* cols) const {
  std::copy(impl_->hess_rows.begin(), impl_->hess_rows.end(), rows);
  std::copy(impl_->hess_cols.begin(), impl_->hess_cols.end(), cols);
}

void TrajectoryProblem::HessianValues(const double* x, double factor, const double* lambda,
                                      double* values) const {
  const Impl& m = *impl_;
  if (lambda != nullptr) m.UpdateContacts(x);
  const int n = m.n;
  std::fill(values, values + m.hess_rows.size(), 0.0);
  const Impl::States s = m.Decode(x);
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, 12>;
  double av = 0;
  for (int i = 0; i + 1 < n; ++i) av += (s.p[i + 1] - s.p[i]).norm();
  av /= double(n - 1);
  const Eigen::Matrix3d eye = Eigen::Matrix3d::Identity();
  Impl::VisibilityTerms vis;
  for (int k = 0; k + 1 < n; ++k) {
    // Local columns: p_k, d_k, p_{k+1}, d_{k+1}; d are body-frame perturbations.
    Eigen::Matrix<double, 12, 12> h = Eigen::Matrix<double, 12, 12>::Zero();
    auto add = [&h](const Mat& j, double w) { h += w * j.transpose() * j; };
    if (m.w.t_w > 0) {
      Mat j = Mat::Zero(3, 12);
      j.block<3, 3>(0, 0) = -eye;
      j.block<3, 3>(0, 6) = eye;
      add(j, 2 * m.w.t_w);
    }
    if (m.w.a_w > 0) {
      const Eigen::Vector3d b(av - m.opt.align_epsilon, 0, 0);
      Mat j = Mat::Zero(3, 12);
      j.block<3, 3>(0, 0) = eye;
      j.block<3, 3>(0, 3) = -s.r[k] * internal::Skew(b);
      j.block<3, 3>(0, 6) = -eye;
      add(j, 2 * m.w.a_w);
    }
    if (m.w.r_w > 0) {
      Mat j = Mat::Zero(9, 12);
      for (int c = 0; c < 3; ++c) {
        const Eigen::Matrix3d a = -s.r[k] * internal::Skew(eye.col(c));
        const Eigen::Matrix3d bb = s.r[k + 1] * internal::Skew(eye.col(c));
        j.col(3 + c) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(a.data());
        j.col(9 + c) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(bb.data());
      }
      add(j, 2 * m.w.r_w);
    }
    if (m.w.d_w > 0) {
      const Eigen::Vector3d d = s.p[k + 1] - s.p[k];
      const Eigen::Vector3d u =
          d / std::sqrt(d.squaredNorm() + kLengthSmoothing * kLengthSmoothing);
      Mat j = Mat::Zero(1, 12);
      j.block<1, 3>(0, 0) = -u.transpose();
      j.block<1, 3>(0, 6) = u.transpose();
      add(j, 2 * m.w.d_w);
    }
    // Visibility of state k + 1 (state 0 is fixed), reweighted least squares.
    if (m.w.v_w > 0 && !m.objectives.empty() && !m.camera_points.empty()) {
      const int i = k + 1;
      m.Visibility(s, i, &vis);
      for (std::size_t jj = 0; jj < vis.dist.size(); ++jj) {
        if (vis.weight[jj] < 1e-9) continue;
        Mat j = Mat::Zero(3, 12);
        j.block<3, 3>(0, 6) = eye;
        j.block<3, 3>(0, 9) = -s.r[i] * internal::Skew(m.camera_points[vis.camera[jj]]);
        add(j, m.w.v_w * vis.weight[jj] / vis.dist[jj]);
      }
    }
    // Chain rule to the rotation variables, then scatter the lower triangle.
    Eigen::Matrix<double, 12, 12> t = Eigen::Matrix<double, 12, 12>::Identity();
    t.block<3, 3>(3, 3) = s.jr[k];
    t.block<3, 3>(9, 9) = s.jr[k + 1];
    const Eigen::Matrix<double, 12, 12> hw = t.transpose() * h * t;
    const std::array<int, 144>& nz = m.seg_nz[k];
    Eigen::Matrix<double, 12, 12> hc = Eigen::Matrix<double, 12, 12>::Zero();
    const double mult = lambda != nullptr ? std::max(0.0, -lambda[k]) : 0.0;
    if (mult > 0 && !m.contacts[k].empty()) {
      // Soft-min concavity: -lambda / beta * (E_w[g g^T] - E_w[g] E_w[g]^T), in (p, d) coordinates.
      Eigen::Matrix<double, 12, 1> mean = Eigen::Matrix<double, 12, 1>::Zero();
      for (std::size_t j = 0; j < m.contacts[k].size(); ++j) {
        const ObstacleDistance& c = m.contacts[k][j];
        Eigen::Matrix<double, 12, 1> g;
        for (Eigen::Index side = 0; side < 2; ++side) {
          const int i = k + static_cast<int>(side);
          const double share = side == 0 ? c.alpha : 1.0 - c.alpha;
          const Eigen::Vector3d on_body = side == 0 ? c.witness_a : c.witness_b;
          const Eigen::Vector3d b = s.r[i].transpose() * (on_body - s.p[i]);
          g.segment<3>(6 * side) = share * c.normal;
          g.segment<3>(6 * side + 3) = share * b.cross(s.r[i].transpose() * c.normal);
        }
        const double wj = m.weight[k][j];
        hc += wj * g * g.transpose();
        mean += wj * g;
      }
      hc -= mean * mean.transpose();
      hc *= mult / m.opt.collision_temperature;
    }
    const Eigen::Matrix<double, 12, 12> hl = factor * hw + t.transpose() * hc * t;
    for (int a = 0; a < 12; ++a) {
      for (int b = 0; b < 12; ++b) {
        // The table holds each pair once (global row >= column); fixed variables are -1.
        const int e = nz[12 * a + b];
        if (e >= 0) values[e] += hl(a, b);
      }
    }
  }
}

std::vector<double> TrajectoryProblem::SegmentClearance(const double* x) const {
  impl_->UpdateContacts(x);
  std::vector<double> out(n_ - 1);
  for (int k = 0; k + 1 < n_; ++k) out[k] = impl_->Clearance(k);
  return out;
}

}  // namespace aquavis
