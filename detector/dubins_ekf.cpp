#include "detector/dubins_ekf.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Dense>

namespace storm::detector {

void EkfConfig::validate() const {
  for (const auto& [name, v] : {std::pair{"sigma_turn", sigma_turn},
                                {"sigma_climb", sigma_climb},
                                {"sigma_accel", sigma_accel},
                                {"sigma_pos", sigma_pos},
                                {"sigma_meas", sigma_meas},
                                {"init_speed", init_speed}})
    if (!(v > 0 && v < 100))
      throw std::invalid_argument(fmt::format("ekf.{} = {}: allowed (0, 100)", name, v));
}

DubinsEkf::DubinsEkf(const EkfConfig& config) : config_(config) { config_.validate(); }

void DubinsEkf::init(const Eigen::Vector3d& position) {
  x_.setZero();
  x_.head<3>() = position;
  P_.setZero();
  P_.topLeftCorner<3, 3>().diagonal().setConstant(config_.sigma_meas * config_.sigma_meas);
  P_(THETA, THETA) = M_PI * M_PI;
  P_(PHI, PHI) = 0.25 * M_PI * M_PI;
  P_(V, V) = config_.init_speed * config_.init_speed;
}

DubinsEkf::State DubinsEkf::f(const State& x, double dt) {
  const double ct = std::cos(x[THETA]), st = std::sin(x[THETA]), cp = std::cos(x[PHI]), sp = std::sin(x[PHI]);
  State n = x;
  n[X] += x[V] * cp * ct * dt;
  n[Y] += x[V] * cp * st * dt;
  n[Z] += x[V] * sp * dt;
  return n;
}

DubinsEkf::Cov DubinsEkf::jacobian(const State& x, double dt) {
  const double ct = std::cos(x[THETA]), st = std::sin(x[THETA]), cp = std::cos(x[PHI]), sp = std::sin(x[PHI]);
  const double v = x[V];
  Cov F = Cov::Identity();
  F(X, THETA) = -v * cp * st * dt;
  F(X, PHI) = -v * sp * ct * dt;
  F(X, V) = cp * ct * dt;
  F(Y, THETA) = v * cp * ct * dt;
  F(Y, PHI) = -v * sp * st * dt;
  F(Y, V) = cp * st * dt;
  F(Z, PHI) = v * cp * dt;
  F(Z, V) = sp * dt;
  return F;
}

void DubinsEkf::predict(double dt) {
  if (!(dt >= 0)) return;
  const Cov F = jacobian(x_, dt);
  x_ = f(x_, dt);
  // Inputs (turn rate, climb rate, acceleration) as white noise over dt, and position noise.
  Cov Q = Cov::Zero();
  Q.topLeftCorner<3, 3>().diagonal().setConstant(config_.sigma_pos * config_.sigma_pos * dt);
  Q(THETA, THETA) = config_.sigma_turn * config_.sigma_turn * dt;
  Q(PHI, PHI) = config_.sigma_climb * config_.sigma_climb * dt;
  Q(V, V) = config_.sigma_accel * config_.sigma_accel * dt;
  P_ = F * P_ * F.transpose() + Q;
  normalise();
}

void DubinsEkf::update(const Eigen::Vector3d& z) {
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>().setIdentity();
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * config_.sigma_meas * config_.sigma_meas;
  const Eigen::Vector3d y = z - x_.head<3>();
  const Eigen::Matrix3d S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, 6, 3> K = P_ * H.transpose() * S.ldlt().solve(Eigen::Matrix3d::Identity());
  x_ += K * y;
  const Cov I_KH = Cov::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  normalise();
}

Eigen::Vector3d DubinsEkf::velocity() const {
  const double cp = std::cos(x_[PHI]);
  return x_[V] * Eigen::Vector3d(cp * std::cos(x_[THETA]), cp * std::sin(x_[THETA]), std::sin(x_[PHI]));
}

// Keeps the state in its canonical range: v >= 0 (a negative speed is the same motion with
// heading + pi and climb negated), theta in (-pi, pi], phi in [-pi/2, pi/2]; P symmetric.
void DubinsEkf::normalise() {
  if (x_[V] < 0) {
    x_[V] = -x_[V];
    x_[THETA] += M_PI;
    x_[PHI] = -x_[PHI];
  }
  x_[PHI] = std::clamp(x_[PHI], -M_PI / 2, M_PI / 2);
  x_[THETA] = std::remainder(x_[THETA], 2 * M_PI);
  P_ = 0.5 * (P_ + P_.transpose());
}

}  // namespace storm::detector
