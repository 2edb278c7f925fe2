#pragma once
// The original's DBSCAN (onboard_detector/dbscan.cpp), indexed: the same labels, found through a
// grid instead of its quadratic scan. Its rules, kept:
// - points are floats; a neighbour is within `eps` in SQUARED distance (the float differences
//   squared and summed in double, compared with the float eps), the point itself included;
// - a point is a core point with at least `min_points` neighbours;
// - a new cluster takes every neighbour of its first core point, even a border point an earlier
//   cluster had taken; later core points take only unlabelled neighbours;
// - a point that is no core point is not marked as noise (the original marks a copy), so a later
//   cluster may still take it; clusters are numbered from 1 in the order their first core point
//   comes; unclustered points keep -1.
#include <vector>

#include <Eigen/Core>

namespace storm::detector::lvdot {

/// Cluster ids per point (1, 2, ...; -1: none), as the original's m_points[i].clusterID.
std::vector<int> dbscan(const std::vector<Eigen::Vector3f>& points, float eps, int min_points);

}  // namespace storm::detector::lvdot
