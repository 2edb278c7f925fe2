#pragma once
// The EKF of STORM's tracker (paper, Sec. III-A.2): the constant-acceleration Dubins-plane model
// with state x = [x y z theta phi v] (position, heading, climb angle, speed), dynamics eq. (2)
//   xdot = [v c_phi c_theta, v c_phi s_theta, v s_phi, thetadot, phidot, a],
// whose inputs (turn rate, climb rate, acceleration) are unknown and enter as process noise.
// Discretised over dt (Euler, which is exact while the motion is straight), linearised with the
// analytic Jacobian F; measurements are positions, h(x) = [x y z].
#include <Eigen/Core>

namespace storm::detector {

struct EkfConfig {
  double sigma_turn = 2.0;   // rad/s, 1 sigma of the turn rate (white, per second)
  double sigma_climb = 1.0;  // rad/s, of the climb rate
  double sigma_accel = 4.0;  // m/s^2, of the acceleration
  double sigma_pos = 0.05;   // m/sqrt(s), unmodelled position noise
  double sigma_meas = 0.08;  // m, 1 sigma of a cluster centroid
  double init_speed = 2.0;   // m/s, 1 sigma of the speed of a new track
  void validate() const;
};

class DubinsEkf {
 public:
  using State = Eigen::Matrix<double, 6, 1>;
  using Cov = Eigen::Matrix<double, 6, 6>;
  enum Index { X = 0, Y, Z, THETA, PHI, V };

  explicit DubinsEkf(const EkfConfig& config = {});
  /// A new track at `position`, at rest, heading and climb unknown.
  void init(const Eigen::Vector3d& position);
  /// Propagates by dt >= 0 (eq. 3): x = f(x), P = F P F^T + Q.
  void predict(double dt);
  /// Updates with a position measurement (eqs. 4-7), Joseph form.
  void update(const Eigen::Vector3d& z);

  [[nodiscard]] const State& state() const { return x_; }
  [[nodiscard]] const Cov& covariance() const { return P_; }
  [[nodiscard]] Eigen::Vector3d position() const { return x_.head<3>(); }
  [[nodiscard]] Eigen::Vector3d velocity() const;

  /// The discrete dynamics and their Jacobian, exposed for tests.
  static State f(const State& x, double dt);
  static Cov jacobian(const State& x, double dt);

 private:
  void normalise();
  EkfConfig config_;
  State x_ = State::Zero();
  Cov P_ = Cov::Identity();
};

}  // namespace storm::detector
