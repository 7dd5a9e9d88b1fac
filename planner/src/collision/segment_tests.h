// Exact segment-shape intersection tests for sight lines (internal). Every test takes the
// segment a + t (b - a), t in [0, 1], in the shape's own frame (the shape centred at the origin;
// a cylinder's axis along z) and counts touching as meeting.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace aquavis::internal {

/// The slab test: the segment meets the box [lo, hi].
bool SegmentMeetsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi);

/// The segment's closest point to the origin is within r.
bool SegmentMeetsSphere(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r);

/// The segment meets the cylinder of radius r about the z axis, |z| <= half: the parameter
/// interval inside the slab and the one inside the infinite cylinder overlap.
bool SegmentMeetsCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r,
                          double half);

/// The segment meets the triangle v[0..2] (Moller and Trumbore's test, both faces). A segment in
/// the triangle's plane does not meet it: a sight line along a plane sees past it.
bool SegmentMeetsTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const std::vector<Eigen::Vector3d>& v);

}  // namespace aquavis::internal
