#pragma once
// classificationCB: which tracks are dynamic this tick, and the output size gate.
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "detector/lvdot/config.hpp"
#include "detector/lvdot/tracker.hpp"

namespace storm::detector::lvdot {

struct DynamicBox {
  Box box;
  uint32_t id;
};

class NearestIndex;

class Classifier {
 public:
  Classifier();
  ~Classifier();
  Classifier(Classifier&&) noexcept;
  Classifier& operator=(Classifier&&) noexcept;
  /// Marks this tick's entry of each track (is_dynamic_candidate, is_dynamic) and returns the
  /// dynamic boxes that pass the target-size gate, in track order.
  std::vector<DynamicBox> classify(std::vector<Track>& tracks, const Config& config);

 private:
  // The nearest-point index of each old cloud a vote compares with, kept while a vote uses it
  // (a scan's cloud is compared with on several ticks).
  struct Cached {
    SharedPoints cloud;
    std::unique_ptr<NearestIndex> index;
    uint64_t used = 0;
  };
  std::unordered_map<const Points*, Cached> cache_;
  uint64_t tick_ = 0;
};

}  // namespace storm::detector::lvdot
