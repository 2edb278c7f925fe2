#pragma once
// A top view of a scenario (OpenCV): the room, the obstacles by kind, the sensor and its keep-clear
// circle, and every actor's path over the whole duration, with a 1 m grid and a legend.
#include <string>

#include "scenarios/builder.hpp"

namespace storm::scenarios {

/// Writes the PNG (through a temporary file). Throws std::runtime_error if it cannot be written.
void write_top_view(const BuiltScenario& scenario, const std::string& png_path, int pixels_per_metre = 60);

}  // namespace storm::scenarios
