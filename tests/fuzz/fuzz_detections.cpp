// Recorded detections (storm score --detections): tracks by stamp, or an InputError naming the
// file, line and column.
#include <cstdint>

#include "fuzz_util.hpp"
#include "harness/external.hpp"
#include "harness/source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = storm::fuzz::scratch() / "detections.csv";
  storm::fuzz::write(file, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    (void)storm::harness::read_detections_csv(file.string());
  } catch (const storm::harness::InputError&) {
  }
  return 0;
}
