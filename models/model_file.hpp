#pragma once
// Reading a model file's header (models/README.md, "Model files"); model_file() in gridnet.hpp
// writes one. Used by GridNet::load only.
#include <string>

namespace storm::models {

struct CheckedFile {
  std::string config, archive;  // the configuration line's text, the LibTorch archive
};
/// The file's configuration text and archive once header, size and SHA-256 check out; throws
/// ModelError naming the file otherwise.
CheckedFile checked_file(const std::string& path);

}  // namespace storm::models
