#include "ros_messages.h"

#include <sensor_msgs/PointField.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include "aquavis/v1/eigen_conversions.h"

namespace aquavis::ros_bridge {
namespace {

// The offset and type of a named field; false with `why` if it cannot be read as a coordinate.
bool FindField(const sensor_msgs::PointCloud2& c, const std::string& name, std::uint32_t* offset,
               std::uint8_t* type, std::string* why) {
  for (const sensor_msgs::PointField& f : c.fields) {
    if (f.name != name) continue;
    if (f.datatype != sensor_msgs::PointField::FLOAT32 &&
        f.datatype != sensor_msgs::PointField::FLOAT64) {
      *why = "fields." + name + ": must be FLOAT32 or FLOAT64, got datatype " +
             std::to_string(f.datatype);
      return false;
    }
    const std::uint32_t size = f.datatype == sensor_msgs::PointField::FLOAT32 ? 4 : 8;
    if (f.offset + size > c.point_step) {
      *why = "fields." + name + ": offset " + std::to_string(f.offset) + " beyond point_step " +
             std::to_string(c.point_step);
      return false;
    }
    *offset = f.offset;
    *type = f.datatype;
    return true;
  }
  *why = "fields: no '" + name + "' field";
  return false;
}

double ReadCoordinate(const std::uint8_t* p, std::uint8_t type) {
  if (type == sensor_msgs::PointField::FLOAT32) {
    float v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  double v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

std_msgs::ColorRGBA Colour(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

std_msgs::ColorRGBA Seeing(bool sees, float alpha) {
  return sees ? Colour(0.1F, 0.7F, 0.2F, alpha) : Colour(0.85F, 0.1F, 0.1F, alpha);
}

geometry_msgs::Point Point(const Eigen::Vector3d& p) {
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}

bool Sees(const v1::PlanResponse& r, int i) {
  return i < r.metrics().states_size() && r.metrics().states(i).visible_objectives_size() > 0;
}

visualization_msgs::Marker Marker(const std_msgs::Header& h, const std::string& ns, int id,
                                  int type) {
  visualization_msgs::Marker m;
  m.header = h;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  return m;
}

// One camera's pyramid to depth d as 8 line segments (4 edges from the apex, 4 around the base).
void AddFrustum(const Eigen::Isometry3d& camera, const v1::Camera& c, double d,
                std::vector<geometry_msgs::Point>* lines) {
  const double y = d * std::tan(0.5 * c.hfov()), z = d * std::tan(0.5 * c.vfov());
  const Eigen::Vector3d apex = camera.translation();
  Eigen::Vector3d corner[4];
  const double sy[4] = {1, -1, -1, 1}, sz[4] = {1, 1, -1, -1};
  for (int k = 0; k < 4; ++k) corner[k] = camera * Eigen::Vector3d(d, sy[k] * y, sz[k] * z);
  for (int k = 0; k < 4; ++k) {
    lines->push_back(Point(apex));
    lines->push_back(Point(corner[k]));
    lines->push_back(Point(corner[k]));
    lines->push_back(Point(corner[(k + 1) % 4]));
  }
}

diagnostic_msgs::KeyValue Value(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  return kv;
}

std::string Number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace

bool PointsFromCloud(const sensor_msgs::PointCloud2& c, std::vector<Eigen::Vector3f>* points,
                     std::size_t* dropped, std::string* why) {
  points->clear();
  *dropped = 0;
  if (c.is_bigendian) return *why = "is_bigendian: big-endian clouds are not supported", false;
  const std::uint64_t n = std::uint64_t{c.width} * c.height;
  if (c.row_step < std::uint64_t{c.width} * c.point_step) {
    return *why = "row_step: " + std::to_string(c.row_step) + " is less than width x point_step",
           false;
  }
  if (c.data.size() != std::uint64_t{c.row_step} * c.height) {
    return *why = "data: " + std::to_string(c.data.size()) +
                  " bytes, expected row_step x height = " +
                  std::to_string(std::uint64_t{c.row_step} * c.height),
           false;
  }
  std::uint32_t off[3];
  std::uint8_t type[3];
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (!FindField(c, names[k], &off[k], &type[k], why)) return false;
  }
  points->reserve(n);
  for (std::uint32_t row = 0; row < c.height; ++row) {
    for (std::uint32_t col = 0; col < c.width; ++col) {
      const std::uint8_t* p =
          c.data.data() + std::uint64_t{row} * c.row_step + std::uint64_t{col} * c.point_step;
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) v[k] = ReadCoordinate(p + off[k], type[k]);
      const Eigen::Vector3f f = v.cast<float>();
      if (f.allFinite()) {
        points->push_back(f);
      } else {
        ++*dropped;
      }
    }
  }
  return true;
}

geometry_msgs::Pose PoseMsg(const Eigen::Vector3d& position, const Eigen::Quaterniond& q) {
  geometry_msgs::Pose m;
  m.position = Point(position);
  m.orientation.w = q.w();
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
  return m;
}

Eigen::Isometry3d IsometryOf(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)
                     .normalized()
                     .toRotationMatrix();
  iso.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  return iso;
}

void TransformPoints(const Eigen::Isometry3d& t, std::vector<Eigen::Vector3f>* points) {
  for (Eigen::Vector3f& p : *points) p = (t * p.cast<double>()).cast<float>();
}

double RollOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y));
}

nav_msgs::Path PathMsg(const v1::PlanResponse& r, const std_msgs::Header& header) {
  nav_msgs::Path path;
  path.header = header;
  for (const v1::TimedPose& t : r.trajectory()) {
    geometry_msgs::PoseStamped ps;
    ps.header = header;
    ps.header.stamp = header.stamp + ros::Duration(t.time());
    ps.pose = PoseMsg(v1::ToEigen(t.pose().position()), v1::ToEigen(t.pose().orientation()));
    path.poses.push_back(ps);
  }
  return path;
}

geometry_msgs::PoseArray WaypointsMsg(const v1::PlanResponse& r, const std_msgs::Header& header) {
  geometry_msgs::PoseArray a;
  a.header = header;
  const int n = r.waypoints_size();
  double yaw = 0;  // kept across vertical legs, which have no heading of their own
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = v1::ToEigen(r.waypoints(i).position());
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    if (i + 1 < n) {
      d = v1::ToEigen(r.waypoints(i + 1).position()) - p;
    } else if (i > 0) {
      d = p - v1::ToEigen(r.waypoints(i - 1).position());
    }
    if (d.head<2>().norm() > 1e-9) yaw = std::atan2(d.y(), d.x());
    const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(r.waypoints(i).roll(), Eigen::Vector3d::UnitX());
    a.poses.push_back(PoseMsg(p, q));
  }
  return a;
}

visualization_msgs::MarkerArray MarkersMsg(const v1::PlanResponse& r,
                                           const std_msgs::Header& header, double frustum_range) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray a;
  Marker clear = ::aquavis::ros_bridge::Marker(header, "", 0, Marker::CUBE);
  clear.action = 3;  // DELETEALL (Marker.msg 1.13 has the value, not every header the name)
  a.markers.push_back(clear);
  Marker objectives = ::aquavis::ros_bridge::Marker(header, "objectives", 0, Marker::SPHERE_LIST);
  objectives.scale.x = objectives.scale.y = objectives.scale.z = 0.25;
  objectives.color = Colour(1.0F, 0.8F, 0.0F, 1.0F);
  for (const v1::Vector3& o : r.objectives()) objectives.points.push_back(Point(v1::ToEigen(o)));
  a.markers.push_back(objectives);
  Marker line = ::aquavis::ros_bridge::Marker(header, "trajectory", 0, Marker::LINE_STRIP);
  line.scale.x = 0.03;
  line.color = Colour(0.1F, 0.3F, 0.9F, 1.0F);
  const Eigen::Vector3d body = v1::ToEigen(r.robot().body_size());
  for (int i = 0; i < r.trajectory_size(); ++i) {
    const Eigen::Isometry3d pose = v1::ToIsometry(r.trajectory(i).pose());
    line.points.push_back(Point(pose.translation()));
    Marker box = ::aquavis::ros_bridge::Marker(header, "bodies", i, Marker::CUBE);
    box.pose = PoseMsg(pose.translation(), Eigen::Quaterniond(pose.linear()));
    box.scale.x = body.x();
    box.scale.y = body.y();
    box.scale.z = body.z();
    box.color = Seeing(Sees(r, i), 0.35F);
    a.markers.push_back(box);
    Marker frusta = ::aquavis::ros_bridge::Marker(header, "frusta", i, Marker::LINE_LIST);
    frusta.scale.x = 0.01;
    frusta.color = Seeing(Sees(r, i), 0.9F);
    for (const v1::Camera& c : r.robot().cameras()) {
      AddFrustum(pose * v1::ToIsometry(c.extrinsic()), c, std::min(frustum_range, c.max_range()),
                 &frusta.points);
    }
    if (!frusta.points.empty()) a.markers.push_back(frusta);
  }
  a.markers.push_back(line);
  return a;
}

diagnostic_msgs::DiagnosticStatus Status(unsigned char level, const std::string& name,
                                         const std::string& message) {
  diagnostic_msgs::DiagnosticStatus s;
  s.level = level;
  s.name = name;
  s.hardware_id = "aquavis";
  s.message = message;
  return s;
}

diagnostic_msgs::DiagnosticArray StateMsg(unsigned char level, const std::string& message,
                                          const std_msgs::Header& header) {
  diagnostic_msgs::DiagnosticArray a;
  a.header = header;
  a.status.push_back(Status(level, kInputStatusName, message));
  return a;
}

diagnostic_msgs::DiagnosticArray DiagnosticsMsg(const Report& rep, const std_msgs::Header& header) {
  using diagnostic_msgs::DiagnosticStatus;
  diagnostic_msgs::DiagnosticArray a = StateMsg(DiagnosticStatus::OK, "", header);
  DiagnosticStatus& s = a.status.front();
  s.name = kPlanStatusName;
  auto& v = s.values;
  if (rep.response == nullptr) {
    s.level = DiagnosticStatus::ERROR;
    s.message = rep.code + ": " + rep.message;
  } else {
    const v1::PlanResponse& r = *rep.response;
    const std::string outcome = v1::PlanResponse::Outcome_Name(r.outcome());
    const bool converged = r.outcome() == v1::PlanResponse::CONVERGED ||
                           r.outcome() == v1::PlanResponse::CONVERGED_AFTER_RETRY;
    s.level = converged ? DiagnosticStatus::OK : DiagnosticStatus::WARN;
    s.message = outcome + (r.reason().empty() ? "" : ": " + r.reason());
    v.push_back(Value("outcome", outcome));
    v.push_back(Value("m", Number(r.metrics().m())));
    v.push_back(Value("min_clearance", Number(r.metrics().min_segment_clearance())));
    v.push_back(Value("path_length", Number(r.metrics().path_length())));
    v.push_back(Value("states", std::to_string(r.trajectory_size())));
    v.push_back(Value("objectives", std::to_string(r.objectives_size())));
    if (r.unknown().measured()) {
      v.push_back(Value("unknown_overall", Number(r.unknown().overall())));
      v.push_back(Value("unknown_worst", Number(r.unknown().worst())));
      v.push_back(Value("unknown_worst_segment", std::to_string(r.unknown().worst_segment())));
    }
  }
  v.push_back(Value("code", rep.code));
  v.push_back(Value("round_trip", Number(rep.round_trip)));
  v.push_back(Value("obstacle_points", std::to_string(rep.obstacle_points)));
  v.push_back(Value("feature_points", std::to_string(rep.feature_points)));
  v.push_back(Value("dropped_points", std::to_string(rep.dropped_points)));
  v.push_back(Value("plans", std::to_string(rep.plans)));
  v.push_back(Value("failures", std::to_string(rep.failures)));
  v.push_back(Value("trigger", rep.trigger));
  v.push_back(Value("server_version", rep.server_version));
  return a;
}

}  // namespace aquavis::ros_bridge
