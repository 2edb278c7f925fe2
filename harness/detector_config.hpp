#pragma once
// Detector configurations from YAML: each detector's defaults (detector::default_config), overridden
// by the file's section for it. Unknown keys, wrong types and values out of range are errors with
// file:line, as for scenario files.
#include <string>

#include "detector/detector.hpp"

namespace storm::harness {

/// The configuration of detector `name`: its defaults, overridden by the file's `name:` section
/// (when the file has one). Throws scenarios::ScenarioError (file:line) or std::invalid_argument.
detector::DetectorConfig load_detector_config(const std::string& file, const std::string& name);
detector::DetectorConfig parse_detector_config(const std::string& yaml, const std::string& file,
                                               const std::string& name);

}  // namespace storm::harness
