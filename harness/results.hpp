#pragma once
// A job's results on disk (schema in harness/README.md): results.json (per detector: metrics at
// the table thresholds, curves over DistThresh, recall breakdowns, per-stage ms per scan) and
// frames.csv (one row per match, miss and false positive). Both written through temporary names.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/result.hpp"

namespace storm::harness {

inline constexpr const char* kResultsSchema = "storm-sil/results/2";
inline constexpr const char* kResultsSchemaV1 = "storm-sil/results/1";  // read too: strict scoring only
inline constexpr const char* kRunSchema = "storm-sil/run/1";

/// The scores: the same bytes for the same inputs and seeds, however many jobs ran beside.
nlohmann::ordered_json results_json(const RunResult& r);
/// What varies between identical runs: per-scan times and the command line (run.json).
nlohmann::ordered_json run_json(const RunResult& r);
std::string frames_csv(const RunResult& r);
/// Writes frames.csv, detections/<detector>.csv (every frame's tracks, for storm score), run.json
/// and, last, results.json into `dir` (created).
void write_results(const std::filesystem::path& dir, const RunResult& r);
/// A detector name as a file name: characters other than letters, digits, '-', '_', '.' become '_'.
std::string file_name(const std::string& detector);

/// Reads a results.json written by write_results, with the run.json beside it when there is one
/// (rows are not in it: left empty). Throws
/// InputError naming the file and what is wrong.
RunResult read_results(const std::filesystem::path& file);

/// The paper's Table I layout: one row per detector, DistThresh 0.75 / 0.5 / 0.25 m, precision,
/// recall, F1 and position error; the best per column marked '*'.
void print_table(std::FILE* out, const std::vector<std::string>& names,
                 const std::vector<std::array<Metrics, 3>>& metrics);
void print_table(std::FILE* out, const RunResult& r, Scoring scoring = Scoring::paper);
/// The scenario's faults, one row per fault and detector (harness/faults.hpp); nothing without faults.
void print_faults(std::FILE* out, const RunResult& r);
/// One line saying how a table was scored.
std::string scoring_note(Scoring scoring);
/// Recall by kind, speed, visibility and proximity bin at 0.5 m, one column per detector.
void print_breakdown(std::FILE* out, const RunResult& r);

}  // namespace storm::harness
