// The original's association, filter and history rules, with its number types (Eigen's dynamic
// matrices and vectors, so that sums come out in the same order) and its quirks: the feature
// similarity's NaN (a zero feature) never matches; the velocity observation reads the track's
// entry min(10, length) - 1 back; a box within 40 % of the last entry's size takes that size once
// the track is 10 entries long.
#include "detector/lvdot/tracker.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace storm::detector::lvdot {

KalmanFilter::KalmanFilter(const Box& box, const Config& config) {
  const double dt = config.time_step;
  const auto& k = config.kalman_filter_param;
  states_ = Eigen::MatrixXd::Zero(6, 1);
  states_(0) = box.x;
  states_(1) = box.y;
  A_.resize(6, 6);
  A_ << 1, 0, dt, 0, 0.5 * std::pow(dt, 2), 0,  //
      0, 1, 0, dt, 0, 0.5 * std::pow(dt, 2),    //
      0, 0, 1, 0, dt, 0,                        //
      0, 0, 0, 1, 0, dt,                        //
      0, 0, 0, 0, 1, 0,                         //
      0, 0, 0, 0, 0, 1;
  H_ = Eigen::MatrixXd::Identity(6, 6);
  P_ = Eigen::MatrixXd::Identity(6, 6) * k[0];
  Q_ = Eigen::MatrixXd::Identity(6, 6);
  R_ = Eigen::MatrixXd::Identity(6, 6);
  for (int i = 0; i < 6; ++i) {
    Q_(i, i) *= k[static_cast<size_t>(1 + i / 2)];
    R_(i, i) *= k[static_cast<size_t>(4 + i / 2)];
  }
}

// kalman_filter::estimate, expression for expression (the control input is zero).
void KalmanFilter::estimate(const Eigen::MatrixXd& z) {
  const Eigen::MatrixXd B = Eigen::MatrixXd::Zero(6, 6), u = Eigen::MatrixXd::Zero(6, 1);
  states_ = A_ * states_ + B * u;
  P_ = A_ * P_ * A_.transpose() + Q_;
  const Eigen::MatrixXd S = R_ + H_ * P_ * H_.transpose();
  const Eigen::MatrixXd K = P_ * H_.transpose() * S.inverse();
  states_ = states_ + K * (z - H_ * states_);
  P_ = (Eigen::MatrixXd::Identity(P_.rows(), P_.cols()) - K * H_) * P_;
}

namespace {

// genFeatHelper: 3 position (relative to the robot), 3 size, 3 cloud-centre entries, weighted;
// NaN and infinite entries zeroed.
std::vector<Eigen::VectorXd> features(const std::vector<Box>& boxes, const std::vector<Eigen::Vector3d>& centers,
                                      const Eigen::Vector3d& robot, const Config& config) {
  const auto& w = config.feature_weight;
  std::vector<Eigen::VectorXd> out(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(10);
    f(0) = (boxes[i].x - robot(0)) * w[0];
    f(1) = (boxes[i].y - robot(1)) * w[1];
    f(2) = (boxes[i].z - robot(2)) * w[2];
    f(3) = boxes[i].x_width * w[3];
    f(4) = boxes[i].y_width * w[4];
    f(5) = boxes[i].z_width * w[5];
    f(6) = centers[i](0) * w[6];
    f(7) = centers[i](1) * w[7];
    f(8) = centers[i](2) * w[8];
    for (Eigen::Index j = 0; j < f.size(); ++j)
      if (std::isnan(f(j)) || std::isinf(f(j))) f(j) = 0;
    out[i] = f;
  }
  return out;
}

}  // namespace

// findBestMatch: per box, over every track whose (propagated) width is within max_size_diff_range
// and whose propagated centre is within max_match_range in the plane, the highest sum of the
// cosine similarities to the track's last box and to its propagation.
std::vector<int> BoxTracker::best_match(const Detections& cur, const Eigen::Vector3d& robot,
                                        const Config& config) const {
  const double dt = config.time_step;
  std::vector<Box> prev, proped;
  std::vector<Eigen::Vector3d> prev_c, proped_c;
  for (const Track& t : tracks_) {
    prev.push_back(t.boxes[0]);
    prev_c.push_back(t.centers[0]);
    Box p = t.boxes[0];
    p.x += p.Vx * dt;
    p.y += p.Vy * dt;
    proped.push_back(p);
    Eigen::Vector3d c = t.centers[0];
    c(0) += p.Vx * dt;
    c(1) += p.Vy * dt;
    proped_c.push_back(c);
  }
  const auto cur_f = features(cur.boxes, cur.centers, robot, config);
  const auto prev_f = features(prev, prev_c, robot, config);
  const auto proped_f = features(proped, proped_c, robot, config);
  std::vector<int> match(cur.boxes.size(), -1);
  for (size_t i = 0; i < cur.boxes.size(); ++i) {
    const Box& b = cur.boxes[i];
    double best = -1;
    for (size_t j = 0; j < proped.size(); ++j) {
      const Box& p = proped[j];
      const double pw = std::max(p.x_width, p.y_width), cw = std::max(b.x_width, b.y_width);
      if (!(std::abs(pw - cw) < config.max_size_diff_range)) continue;
      if (!(std::pow(std::pow(p.x - b.x, 2) + std::pow(p.y - b.y, 2), 0.5) < config.max_match_range)) continue;
      const double sim_prev = prev_f[j].dot(cur_f[i]) / (prev_f[j].norm() * cur_f[i].norm());
      const double sim_proped = proped_f[j].dot(cur_f[i]) / (proped_f[j].norm() * cur_f[i].norm());
      const double sim = sim_prev + sim_proped;
      if (sim > best) {
        best = sim;
        match[i] = static_cast<int>(j);
      }
    }
  }
  return match;
}

// kalmanFilterAndUpdateHist.
void BoxTracker::update(const Detections& cur, const std::vector<int>& match, const Config& config) {
  const double dt = config.time_step;
  std::vector<int> uses(tracks_.size(), 0), used(tracks_.size(), 0);
  for (const int j : match)
    if (j >= 0) ++uses[static_cast<size_t>(j)];
  std::vector<Track> next;
  next.reserve(cur.boxes.size());
  for (size_t i = 0; i < cur.boxes.size(); ++i) {
    const Box& det = cur.boxes[i];
    Box est;
    const int j = match[i];
    if (j >= 0) {
      const auto uj = static_cast<size_t>(j);
      const Track& old = tracks_[uj];
      // The observation from the old history, before it is inherited.
      Eigen::MatrixXd z(6, 1);
      z(0) = det.x;
      z(1) = det.y;
      const int k = std::min(config.kalman_filter_averaging_frames, static_cast<int>(old.boxes.size()));
      const Box& back = old.boxes[static_cast<size_t>(k - 1)];
      z(2) = (det.x - back.x) / (dt * k);
      z(3) = (det.y - back.y) / (dt * k);
      z(4) = (z(2) - back.Vx) / (dt * k);
      z(5) = (z(3) - back.Vy) / (dt * k);
      // A history inherited twice is copied; its last inheritor takes it.
      const bool first = used[uj] == 0, last = ++used[uj] == uses[uj];
      if (last)
        next.push_back(std::move(tracks_[uj]));
      else
        next.push_back(tracks_[uj]);
      if (!first) next.back().id = next_id_++;
      Track& t = next.back();
      t.filter.estimate(z);
      est.x = t.filter.output(0);
      est.y = t.filter.output(1);
      est.z = det.z;
      est.Vx = t.filter.output(2);
      est.Vy = t.filter.output(3);
      est.Ax = t.filter.output(4);
      est.Ay = t.filter.output(5);
      est.x_width = det.x_width;
      est.y_width = det.y_width;
      est.z_width = det.z_width;
      est.is_dynamic = det.is_dynamic;
      est.is_human = det.is_human;
    } else {
      Track t;
      t.filter = KalmanFilter(det, config);
      t.id = next_id_++;
      next.push_back(std::move(t));
      est = det;
    }
    Track& t = next.back();
    if (static_cast<int>(t.boxes.size()) == config.history_size) {
      t.boxes.pop_back();
      t.clouds.pop_back();
      t.centers.pop_back();
    }
    t.boxes.push_front(est);
    t.clouds.push_front(cur.clusters[i]);
    t.centers.push_front(cur.centers[i]);
  }
  for (Track& t : next) {
    if (static_cast<int>(t.boxes.size()) < config.fix_size_history_threshold) continue;
    Box& b = t.boxes[0];
    const Box& last = t.boxes[1];
    const double th = config.fix_size_dimension_threshold;
    if (std::abs(b.x_width - last.x_width) / last.x_width <= th &&
        std::abs(b.y_width - last.y_width) / last.y_width <= th &&
        std::abs(b.z_width - last.z_width) / last.z_width <= th) {
      b.x_width = last.x_width;
      b.y_width = last.y_width;
      b.z_width = last.z_width;
    }
  }
  tracks_ = std::move(next);
}

void BoxTracker::step(const Detections& cur, const Eigen::Vector3d& robot, bool fresh, const Config& config) {
  std::vector<int> match;
  if (tracks_.empty())
    match.assign(cur.boxes.size(), -1);  // every box starts a track
  else if (fresh)
    match = best_match(cur, robot, config);
  if (match.empty()) {
    tracks_.clear();
    return;
  }
  update(cur, match, config);
}

}  // namespace storm::detector::lvdot
