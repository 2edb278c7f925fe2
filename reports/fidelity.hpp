#pragma once
// How close our tables come to the lab's (harness/README.md, "Fidelity"): every cell of the
// paper's Tables I and II (reports/paper_tables.csv) beside ours with the difference, and per
// method one figure of merit, the mean |difference| of recall at 0.5 m over the paper's rows.
// The paper's rows are matched to our results by actor kind (people: Table I, quadcopter:
// Table II) and clutter level (the scenario's obstacle count); methods by name, a recorded
// "dynablox-original" counting as the paper's Dynablox.
#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/report.hpp"

namespace storm::reports {

struct PaperCell {
  std::string table, kind, method;  // "I" | "II"; human | quadcopter; storm-sil's method name
  int obstacles = 0;
  double dist = 0;  // m
  double precision = 0, recall = 0, f1 = 0, pos_err = 0;
  int line = 0;  // in the paper's .tex
};

/// reports/paper_tables.csv (from the working folder, else the source tree).
std::string paper_tables_file();
/// Throws InputError naming the file and line of a malformed row.
std::vector<PaperCell> read_paper_tables(const std::filesystem::path& file);

/// The paper's name for one of ours ("dynablox-original" -> "dynablox"), or empty.
std::string paper_method(const std::string& name);
/// What the worlds were fitted to (Dynablox), said beside every fidelity table: the rest is predicted.
const char* calibration_note();

struct FidelityRow {
  const LevelResult* level = nullptr;
  std::string kind;  // human | quadcopter
  int obstacles = 0;
  /// method -> ours at 0.75 / 0.5 / 0.25 m (the paper's scoring)
  std::map<std::string, std::array<Metrics, 3>> ours;
  /// method -> the paper's cells at 0.75 / 0.5 / 0.25 m, where the paper has the method's row
  std::map<std::string, std::array<const PaperCell*, 3>> paper;
};

struct Fidelity {
  std::vector<std::string> methods;
  std::vector<FidelityRow> rows;  // our levels, in report order; rows without a paper row included
  std::vector<PaperCell> cells;   // the paper's table (owned: rows point into it)
  /// method -> mean |our recall - the paper's| at 0.5 m over the rows both have, and how many
  std::map<std::string, std::pair<double, size_t>> merit;
};

/// `cells` is moved into the result (rows point into it).
Fidelity compute_fidelity(const ReportData& data, std::vector<PaperCell> cells);

/// The bounds of the calibration (scenarios/README.md): our `method`, on every paper row, within
/// `row` of the paper's recall at 0.5 m, the mean |difference| at most `mean`, precision at least
/// `precision`.
struct FidelityBounds {
  std::string method = "dynablox";
  double row = 0.07, mean = 0.05, precision = 0.95;
};
struct BoundsCheck {
  bool rows_ok = true, mean_ok = true, precision_ok = true;
  size_t rows = 0;
  [[nodiscard]] bool pass() const { return rows > 0 && rows_ok && mean_ok && precision_ok; }
};
BoundsCheck check_bounds(const Fidelity& f, const FidelityBounds& b);

/// Recall at 0.5 m per row: ours, the paper's, the difference, per method; the figures of merit;
/// the bounds' verdict.
void print_fidelity(std::FILE* out, const Fidelity& f, const FidelityBounds& b);
/// The same as Markdown tables, plus every cell of the paper's tables beside ours.
std::string fidelity_markdown(const Fidelity& f, const FidelityBounds& b);
nlohmann::ordered_json fidelity_json(const Fidelity& f, const FidelityBounds& b);

}  // namespace storm::reports
