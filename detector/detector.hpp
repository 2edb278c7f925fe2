#pragma once
// The detector variants behind one interface (ARCHITECTURE.md): `storm-ng` (the OGM pipeline with
// tracking), `dynablox` (our re-implementation of Dynablox's rules: the same free-space MOS, then
// clusters filtered by point count, reported as they are, untracked), `lvdot-nc` (LiDAR-only,
// LV-DOT-style: cluster all points above the floor first, then call a whole cluster dynamic by its
// share of moving points). `storm` (with GridNet) arrives with the GridNet work.
#include <memory>
#include <string>
#include <vector>

#include "detector/frame.hpp"
#include "detector/storm_ng.hpp"

namespace storm::detector {

class Detector {
 public:
  virtual ~Detector() = default;
  /// Objects at the frame's stamp, world frame.
  virtual std::vector<Track> process(const Frame& frame) = 0;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual const StageTimes& last_times() const = 0;
  /// Bad input met so far (frames skipped, points dropped), never a crash.
  [[nodiscard]] virtual const InputWarnings& warnings() const = 0;
};

/// Throws std::invalid_argument naming the allowed names.
std::unique_ptr<Detector> make_detector(const std::string& name);
/// The names make_detector knows now.
const std::vector<std::string>& available_detectors();

}  // namespace storm::detector
