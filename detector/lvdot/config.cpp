#include "detector/lvdot/config.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace storm::detector::lvdot {

namespace {
void check(bool ok, const char* key, double v, const char* allowed) {
  if (!ok) throw std::invalid_argument(fmt::format("lvdot.{} = {}: allowed {}", key, v, allowed));
}
}  // namespace

void Config::validate() const {
  check(time_step > 0 && time_step <= 1, "time_step", time_step, "(0, 1] s");
  check(depth_scale_factor > 0, "depth_scale_factor", depth_scale_factor, "> 0");
  check(depth_min_value >= 0 && depth_min_value < depth_max_value, "depth_min_value", depth_min_value,
        "0 .. depth_max_value m");
  check(depth_max_value > 0 && depth_max_value <= 60, "depth_max_value", depth_max_value, "(0, 60] m");
  check(depth_filter_margin >= 0 && depth_filter_margin <= 1000, "depth_filter_margin", depth_filter_margin,
        "0 .. 1000 px");
  check(depth_skip_pixel >= 1 && depth_skip_pixel <= 64, "depth_skip_pixel", depth_skip_pixel, "1 .. 64 px");
  check(roof_height > ground_height, "roof_height", roof_height, "above ground_height");
  check(voxel_occupied_thresh >= 1, "voxel_occupied_thresh", voxel_occupied_thresh, ">= 1");
  check(dbscan_min_points_cluster >= 1, "dbscan_min_points_cluster", dbscan_min_points_cluster, ">= 1");
  check(dbscan_search_range_epsilon > 0 && dbscan_search_range_epsilon <= 4, "dbscan_search_range_epsilon",
        dbscan_search_range_epsilon, "(0, 4] m^2 (a squared distance)");
  check(lidar_DBSCAN_min_points >= 1, "lidar_DBSCAN_min_points", lidar_DBSCAN_min_points, ">= 1");
  check(lidar_DBSCAN_epsilon > 0 && lidar_DBSCAN_epsilon <= 4, "lidar_DBSCAN_epsilon", lidar_DBSCAN_epsilon,
        "(0, 4] m^2 (a squared distance)");
  check(downsample_threshold >= 1, "downsample_threshold", downsample_threshold, ">= 1 points");
  check(gaussian_downsample_rate >= 1 && gaussian_downsample_rate <= 1000, "gaussian_downsample_rate",
        gaussian_downsample_rate, "1 .. 1000 m (an integer)");
  check(filtering_BBox_IOU_threshold >= 0 && filtering_BBox_IOU_threshold < 1, "filtering_BBox_IOU_threshold",
        filtering_BBox_IOU_threshold, "0 .. 1");
  check(max_match_range > 0, "max_match_range", max_match_range, "> 0 m");
  check(max_size_diff_range > 0, "max_size_diff_range", max_size_diff_range, "> 0 m");
  check(history_size >= 2 && history_size <= 10000, "history_size", history_size, "2 .. 10000");
  check(fix_size_history_threshold >= 2, "fix_size_history_threshold", fix_size_history_threshold, ">= 2");
  check(fix_size_dimension_threshold >= 0, "fix_size_dimension_threshold", fix_size_dimension_threshold, ">= 0");
  for (const double k : kalman_filter_param) check(k > 0, "kalman_filter_param", k, "> 0 (each of the 7)");
  check(kalman_filter_averaging_frames >= 1, "kalman_filter_averaging_frames", kalman_filter_averaging_frames, ">= 1");
  check(frame_skip >= 1 && frame_skip < history_size, "frame_skip", frame_skip, "1 .. history_size - 1");
  check(dynamic_velocity_threshold >= 0, "dynamic_velocity_threshold", dynamic_velocity_threshold, ">= 0 m/s");
  check(dynamic_voting_threshold >= 0 && dynamic_voting_threshold <= 1, "dynamic_voting_threshold",
        dynamic_voting_threshold, "0 .. 1");
  check(frames_force_dynamic >= 0, "frames_force_dynamic", frames_force_dynamic, ">= 0");
  check(frames_force_dynamic_check_range >= 1 && frames_force_dynamic_check_range < history_size,
        "frames_force_dynamic_check_range", frames_force_dynamic_check_range, "1 .. history_size - 1");
  check(dynamic_consistency_threshold >= 1 && dynamic_consistency_threshold <= history_size,
        "dynamic_consistency_threshold", dynamic_consistency_threshold, "1 .. history_size");
  for (const double s : max_object_size) check(s > 0, "max_object_size", s, "> 0 m (each of x, y, z)");
  check(ticks >= 0 && ticks <= 100, "ticks", ticks, "0 (from the stamps) .. 100");
}

}  // namespace storm::detector::lvdot
