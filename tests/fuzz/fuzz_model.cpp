// The model-file loader (GridNet::load): a model, or a ModelError naming the file and what is
// wrong (truncated, another format, weights not matching the configuration).
#include <cstdint>

#include "fuzz_util.hpp"
#include "models/gridnet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = storm::fuzz::scratch() / "model.pt";
  storm::fuzz::write(file, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    (void)storm::models::GridNet::load(file.string());
  } catch (const storm::models::ModelError&) {
  }
  return 0;
}
