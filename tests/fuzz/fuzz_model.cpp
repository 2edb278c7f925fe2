// The model-file loader (GridNet::load): a model, or a ModelError naming the file and what is
// wrong (truncated, another format, weights not matching the configuration).
// STORM_FUZZ_SEED_OUT=FILE fuzz_model -runs=0 writes a tiny valid model (16 x 16 cells, a few
// channels) there: the seed corpus (scripts/sanitize.sh), far smaller than the shipped 18 MB one.
#include <cstdint>
#include <cstdlib>

#include "fuzz_util.hpp"
#include "models/gridnet.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* out = std::getenv("STORM_FUZZ_SEED_OUT")) {
    storm::models::GridNetConfig c;
    c.bev.cells = 16;
    c.history = 2;
    c.pfn_channels = 4;
    c.latent_channels = 2;
    c.velocity_features = 4;
    c.lstm_hidden = 8;
    storm::models::GridNet(c, 1).save(out, "fuzz seed");
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = storm::fuzz::scratch() / "model.pt";
  storm::fuzz::write(file, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    (void)storm::models::GridNet::load(file.string());
  } catch (const storm::models::ModelError&) {
  }
  return 0;
}
