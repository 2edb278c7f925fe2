// The model-file loader (GridNet::load): a model, or a ModelError naming the file and what is
// wrong (truncated, another format, a damaged configuration, weights not matching it).
// Two kinds of input:
//   - anything else: the bytes are the model file (a zip; the seed is a tiny valid model);
//   - text starting "storm-gridnet": the configuration line of a tiny model's file, with the
//     checksum made to match, so that mutations reach the configuration parser and the
//     weights-against-configuration check (in a whole file nearly every mutation just breaks the
//     checksum).
// STORM_FUZZ_SEED_OUT=FILE fuzz_model -runs=0 writes the tiny valid model (16 x 16 cells, a few
// channels, 12 KB) there: the seed corpus (scripts/sanitize.sh), far smaller than the shipped 18 MB one.
#include <c10/util/Logging.h>

#include <cstdint>
#include <cstdlib>
#include <sstream>

#include "fuzz_util.hpp"
#include "models/gridnet.hpp"

namespace {

const storm::models::GridNet& tiny() {
  static storm::models::GridNet net = [] {
    storm::models::GridNetConfig c;
    c.bev.cells = 16;
    c.history = 2;
    c.pfn_channels = 4;
    c.latent_channels = 2;
    c.velocity_features = 4;
    c.lstm_hidden = 8;
    c.width = 2;
    return storm::models::GridNet(c, 1);
  }();
  return net;
}

// Configurations above this size are valid but slow to build (up to 800 MB of LSTM weights are
// allowed): that is construction time, not a parsing question, so the fuzzer skips them.
bool small(const std::string& text) {
  std::istringstream in(text);
  for (std::string kv; in >> kv;) {
    const size_t eq = kv.find('=');
    if (eq != std::string::npos && std::atof(kv.c_str() + eq + 1) > 64) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // LibTorch symbolises a backtrace for every c10::Error (two thirds of the time per input);
  // GridNet::load keeps only what_without_backtrace().
  c10::SetStackTraceFetcher([] { return std::string(); });
  if (const char* out = std::getenv("STORM_FUZZ_SEED_OUT")) tiny().save(out, "fuzz seed");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const auto file = storm::fuzz::scratch() / "model.pt";
  if (in.rfind("storm-gridnet", 0) == 0) {
    const std::string text(in.substr(0, 4096));
    if (!small(text)) return 0;
    static const std::string archive = tiny().archive("fuzz");
    storm::fuzz::write(file, storm::models::model_file(text, archive));
  } else {
    storm::fuzz::write(file, in);
  }
  try {
    (void)storm::models::GridNet::load(file.string());
  } catch (const storm::models::ModelError&) {
  }
  return 0;
}
