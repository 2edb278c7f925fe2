#pragma once
// The room's free floor for an agent of a given clearance, on a 5 cm grid: where it may stand,
// shortest paths between two points (A*, then shortened by line of sight), random free points.
#include <optional>
#include <vector>

#include "scenarios/obstacles.hpp"

namespace storm::scenarios {

class FreeSpace {
 public:
  /// Free = the 5 cm cell's centre is at least `clearance` from every obstacle footprint and from
  /// the walls (so any point of a free cell is within res / sqrt(2) of that).
  FreeSpace(double room_x, double room_y, const std::vector<Obstacle>& obstacles, double clearance,
            double resolution = 0.05);

  [[nodiscard]] bool free(const Vec2& p) const;
  /// Every point of the segment is free (checked every half cell).
  [[nodiscard]] bool segment_free(const Vec2& a, const Vec2& b) const;
  /// Shortest free path from a to b (both must be free), as few straight segments as line of
  /// sight allows; nullopt when b cannot be reached.
  [[nodiscard]] std::optional<std::vector<Vec2>> plan(const Vec2& a, const Vec2& b) const;
  /// A uniformly random free point at least `margin` beyond the clearance, in the largest
  /// connected region of free floor (so that any two such points reach each other); nullopt if
  /// none is found.
  [[nodiscard]] std::optional<Vec2> random_free(sim::Rng& rng, double margin = 0.0) const;
  /// Share of the floor that is free and connected to the largest region.
  [[nodiscard]] double largest_region_share() const;
  /// Distance from p to the nearest obstacle or wall.
  [[nodiscard]] double clearance_at(const Vec2& p) const;
  [[nodiscard]] double clearance() const { return clearance_; }

 private:
  [[nodiscard]] int index(int ix, int iy) const { return iy * nx_ + ix; }
  [[nodiscard]] std::pair<int, int> cell(const Vec2& p) const;
  [[nodiscard]] Vec2 centre(int ix, int iy) const;

  double room_x_, room_y_, clearance_, res_;
  int nx_, ny_;
  const std::vector<Obstacle>* obstacles_;
  std::vector<uint8_t> free_;
  std::vector<int> region_;  // connected region of each free cell (8-neighbours), -1 if not free
  int largest_ = -1;
  size_t largest_cells_ = 0;
};

}  // namespace storm::scenarios
