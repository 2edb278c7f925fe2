#pragma once
// Where the shipped files are (scenarios/..., models/gridnet.pt, reports/plots.py,
// reports/paper_tables.csv): the working folder first, so that a user's edited copy wins; then,
// for an installed program, <prefix>/share/storm-sil next to its bin/; for a program of the build
// tree, the source tree. An installed program never looks into the source tree.
#include <string>

namespace storm::common {

/// `rel` when it exists relative to the working folder, else the installed or the source tree's
/// file of that name (where it should be, when it is nowhere).
std::string data_path(const std::string& rel);

}  // namespace storm::common
