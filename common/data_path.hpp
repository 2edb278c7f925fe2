#pragma once
// Where the shipped files are (scenarios/..., reports/plots.py, reports/paper_tables.csv): the
// working folder first, so that a user's edited copy wins, else the source tree.
#include <string>

namespace storm::common {

/// `rel` when it exists relative to the working folder, else the source tree's file of that name.
std::string data_path(const std::string& rel);

}  // namespace storm::common
