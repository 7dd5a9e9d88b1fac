#include "aquavis/planner/prepared_cloud.h"

#include "aquavis/planner/field_checks.h"

namespace aquavis {

StatusOr<std::shared_ptr<const PreparedCloud>> PreparedCloud::Create(PointCloud points,
                                                                     const std::string& field) {
  AQUAVIS_RETURN_IF_ERROR(checks::CheckCloud(field, points));
  return std::shared_ptr<const PreparedCloud>(new PreparedCloud(std::move(points)));
}

std::size_t PreparedCloud::bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::size_t total = points_.capacity() * sizeof(Eigen::Vector3f) + sizeof(*this);
  for (const auto& [key, entry] : memo_) total += entry.bytes + key.size();
  return total;
}

std::vector<std::string> PreparedCloud::memo_keys() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::string> out;
  for (const auto& [key, entry] : memo_) out.push_back(key);
  return out;
}

std::size_t PreparedCloud::memo_hits() const {
  std::lock_guard<std::mutex> lock(mu_);
  return hits_;
}

}  // namespace aquavis
