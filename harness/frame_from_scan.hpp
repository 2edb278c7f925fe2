#pragma once
// The one place a simulated scan becomes a detector frame: the labels and the ground truth stay
// behind, so the detector sees what a real Livox recording would give it.
#include "detector/frame.hpp"
#include "sim/scan.hpp"

namespace storm::harness {

detector::Frame frame_from_scan(const sim::Scan& scan);

}  // namespace storm::harness
