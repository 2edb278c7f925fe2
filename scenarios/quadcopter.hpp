#pragma once
// Fast quadcopters: an X500-like body and smooth aggressive flights through free space (a
// centripetal Catmull-Rom spline through waypoints, timed along its length so that speed stays
// within max_speed and tangential and centripetal accelerations within 0.7 max_accel each).
#include <memory>
#include <string>
#include <vector>

#include "scenarios/obstacles.hpp"
#include "sim/world.hpp"

namespace storm::scenarios {

/// Position samples of a flight, every `dt` from t0 (hovering at the last point after the end).
struct FlightPath {
  double t0 = 0, dt = 0.01;
  std::vector<sim::Vec3> p;
  [[nodiscard]] sim::Vec3 position(double t) const;
  [[nodiscard]] sim::Vec3 velocity(double t) const;
  [[nodiscard]] sim::Vec3 acceleration(double t) const;
};

/// The flight's curve: segment i (from waypoints[i] to waypoints[i + 1]) at u in [0, 1], a
/// centripetal Catmull-Rom spline (the ends mirrored). Segment i depends on waypoints i-1 .. i+2.
sim::Vec3 spline_point(const std::vector<sim::Vec3>& waypoints, size_t i, double u);

/// Times a flight through the waypoints (first: where it starts, at rest; it comes to rest at
/// the last). Throws std::invalid_argument if the limits are not positive.
FlightPath time_flight(const std::vector<sim::Vec3>& waypoints, double max_speed, double max_accel,
                       double t0);

/// Smallest distance between a flight (as flown until t_end) and the obstacles, horizontally, for
/// those whose top is less than `vertical` below the flight.
double flight_clearance(const FlightPath& f, const std::vector<Obstacle>& obstacles, double vertical,
                        double t_end);

constexpr double kQuadRadius = 0.38;  // m, from the centre to a rotor disc's rim

/// The X500-like body: a 0.5 m (motor to motor) X frame, four 10-inch rotor discs, a central body
/// and landing gear, about 0.2 m tall; tilted along its acceleration as a multirotor flies.
sim::Body make_quadcopter(const std::string& name, std::shared_ptr<const FlightPath> flight, double t_end);

}  // namespace storm::scenarios
