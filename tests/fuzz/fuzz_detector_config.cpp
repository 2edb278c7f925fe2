// Detector configuration YAML (storm --detector-config): defaults overridden per detector, or a
// ScenarioError / std::invalid_argument naming file:line and the allowed values.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "detector/detector.hpp"
#include "harness/detector_config.hpp"
#include "scenarios/loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const auto& name : storm::detector::available_detectors()) {
    if (name == "storm") continue;  // the same keys as storm-ng plus gridnet; loading a model is fuzz_model's
    try {
      const auto c = storm::harness::parse_detector_config(text, "fuzz.yaml", name);
      (void)storm::detector::make_detector(name, c);
    } catch (const storm::scenarios::ScenarioError&) {
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
