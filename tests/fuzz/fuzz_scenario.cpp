// Scenario and suite YAML through the loaders and their validation, then (a valid scenario) the
// builder: every outcome is a spec or a ScenarioError naming file:line, never a crash or a hang.
#include <cstdint>
#include <string>

#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    auto spec = storm::scenarios::parse_scenario(text, "fuzz.yaml");
    // Building simulates nothing but lays out obstacles and paths: keep it short and small.
    if (spec.duration <= 5 && spec.obstacles.random.count <= 40 && spec.actors.size() <= 4)
      (void)storm::scenarios::build_scenario(spec);
  } catch (const storm::scenarios::ScenarioError&) {
  }
  try {
    (void)storm::scenarios::parse_suite(text, "fuzz-suite.yaml");
  } catch (const storm::scenarios::ScenarioError&) {
  }
  return 0;
}
