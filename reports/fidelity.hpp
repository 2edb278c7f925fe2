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
/// What was fitted and what predicted, said beside every fidelity table.
const char* calibration_note();
/// "fitted" (the worlds or its open parameters were chosen so that its rows land on the lab's),
/// "predicted" (nothing was fitted to its rows), or "" (not a method of the paper's).
const char* fit_role(const std::string& method);

struct FidelityRow {
  const LevelResult* level = nullptr;
  std::string kind;  // human | quadcopter
  int obstacles = 0;
  /// method -> ours at 0.75 / 0.5 / 0.25 m (the paper's scoring)
  std::map<std::string, std::array<Metrics, 3>> ours;
  /// method -> the paper's cells at 0.75 / 0.5 / 0.25 m, where the paper has the method's row
  std::map<std::string, std::array<const PaperCell*, 3>> paper;
  /// method -> the lowest and highest recall at 0.5 m of one seed (one scored input)
  std::map<std::string, std::pair<double, double>> spread;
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

/// The bounds of a fit (scenarios/README.md, detector/README.md): our `method`, on every paper row
/// of `kind` (empty: every kind), within `row` of the paper's recall at 0.5 m, the mean
/// |difference| over those rows at most `mean`, precision at least `precision` or, where
/// `precision_within` >= 0, within that of the paper's precision. A precision bound that is not
/// `precision_required` is checked and reported, and does not decide pass().
struct FidelityBounds {
  std::string method = "dynablox";
  double row = 0.07, mean = 0.05, precision = 0.95;
  std::string kind;
  double precision_within = -1;
  bool precision_required = true;
  /// false: a prediction's test (storm against the lab's STORM, issue 35), reported and written to
  /// fidelity.json, never deciding bounds_pass: nothing was fitted to it.
  bool gate = true;
};
struct BoundsCheck {
  bool rows_ok = true, mean_ok = true, precision_ok = true;
  size_t rows = 0;
  double mean = 0;  // mean |difference| over the rows checked
  bool precision_required = true;
  [[nodiscard]] bool pass() const {
    return rows > 0 && rows_ok && mean_ok && (precision_ok || !precision_required);
  }
};
BoundsCheck check_bounds(const Fidelity& f, const FidelityBounds& b);
/// The calibration's bounds, one per fitted method: dynablox (the worlds), lvdot-nc (the worlds,
/// its people rows) and storm-ng (its open parameters); then the prediction's test, not a gate:
/// storm (STORM NG + GridNet) within +-0.07 of the lab's STORM on every row, precision >= 0.97.
std::vector<FidelityBounds> calibration_bounds();
/// Every gating bound whose method has paper rows in `f` passes, and at least one has.
bool bounds_pass(const Fidelity& f, const std::vector<FidelityBounds>& bounds);

/// One bound's verdict in a sentence ("" when its method has no paper row in `f`); `no` is how a
/// failed check is written (the console's "NO", Markdown's "**no**").
std::string bounds_verdict(const Fidelity& f, const FidelityBounds& b, const std::string& no = "NO");
/// "storm-ng (fitted)": the method with its fit_role, if any.
std::string method_label(const std::string& method);
/// A row's seed-to-seed spread of `method`, "0.39-0.93", or "-".
std::string spread_cell(const FidelityRow& row, const std::string& method);

/// Recall at 0.5 m per row: ours, the paper's, the difference, per method, each marked fitted or
/// predicted; the figures of merit; the seed-to-seed spread; the bounds' verdicts.
void print_fidelity(std::FILE* out, const Fidelity& f, const std::vector<FidelityBounds>& bounds);
/// The same as Markdown tables, plus every cell of the paper's tables beside ours.
std::string fidelity_markdown(const Fidelity& f, const std::vector<FidelityBounds>& bounds);
nlohmann::ordered_json fidelity_json(const Fidelity& f, const std::vector<FidelityBounds>& bounds);

}  // namespace storm::reports
