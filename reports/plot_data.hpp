#pragma once
// The figures' data of a report: report.json, in reports/plots.py's schema (curves against
// DistThresh, recall against clutter with the paper's points, recall by breakdown bin, causes).
#include <nlohmann/json.hpp>

#include "reports/report.hpp"

namespace storm::reports {

using json = nlohmann::ordered_json;

json plot_data(const ReportData& d);

}  // namespace storm::reports
