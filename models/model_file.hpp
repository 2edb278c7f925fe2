#pragma once
// Reading a model file's header (models/README.md, "Model files"); model_file() in gridnet.hpp
// writes one. Used by GridNet::load only.
#include <string>

#include "models/gridnet.hpp"

namespace storm::models {

struct CheckedFile {
  std::string config, archive;  // the configuration line's text, the LibTorch archive
};
/// The file's configuration text and archive once header, size and SHA-256 check out; throws
/// ModelError naming the file otherwise.
CheckedFile checked_file(const std::string& path);

/// The configuration line of a model file for `c` ("storm-gridnet/2 resolution=... ").
std::string config_string(const GridNetConfig& c);
/// The configuration a config line names; throws ModelError naming `file` for an unknown key or a
/// value out of GridNetConfig::validate's bounds.
GridNetConfig parse_config(const std::string& s, const std::string& file);

}  // namespace storm::models
