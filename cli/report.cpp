// storm report: results.json files -> a report people would rather look at than read (README.md +
#include <fstream>
#include <iterator>
// index.html + figures), in the layout of the paper's tables.
#include <fmt/format.h>
#include <cxxopts.hpp>

#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "reports/report.hpp"
#include "harness/results.hpp"

namespace storm::cli {

using namespace harness;
using namespace reports;

// storm report's options and help.
static VerbOptions report_verb_options() {
  VerbOptions opts(
      "storm report",
      "Make a report from results: RESULTS are results.json files, or folders holding them (a\n"
      "storm run --out folder, a suite's or sweep's --out folder, searched recursively). Writes\n"
      "README.md and index.html (self-contained: the PNG figures lie beside it) with Tables I and II\n"
      "per clutter level (best and second best marked), precision / recall / F1 / position error\n"
      "against DistThresh, recall against clutter and by visibility, proximity, speed and kind, the\n"
      "runtime table (Table III) and the configs, model hashes, versions and command lines used.\n"
      "The figures need python3-matplotlib (reports/plots.py).\n\n"
      "examples:\n  storm sweep --seeds 1,2 --jobs 2 --out out/sweep\n"
      "  storm report out/sweep --out out/report\n"
      "  storm report out/q26/results.json out/h16/results.json --out out/report --title 'Before the fix'\n");
  opts.add()("out", "folder for the report", cxxopts::value<std::string>())(
      "title", "the report's title", cxxopts::value<std::string>()->default_value("STORM-SIL report"))(
      "preamble", "a Markdown file whose text goes under the title", cxxopts::value<std::string>())("results", "results", cxxopts::value<std::vector<std::string>>());
  opts.positional("results", "RESULTS...");
  return opts;
}

int cmd_report(int argc, char** argv) {
  VerbOptions opts = report_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  if (!r.count("results")) throw UsageError("name at least one results.json file or folder");
  if (!r.count("out")) throw UsageError("--out DIR is required");
  const auto files = find_results(r["results"].as<std::vector<std::string>>());
  std::vector<RunResult> runs;
  std::vector<std::string> names;
  for (const auto& f : files) {
    runs.push_back(read_results(f));
    names.push_back(f.string());
  }
  ReportOptions o;
  o.out = r["out"].as<std::string>();
  o.title = r["title"].as<std::string>();
  if (r.count("preamble")) {
    std::ifstream in(r["preamble"].as<std::string>(), std::ios::binary);
    if (!in) throw InputError(fmt::format("--preamble {}: cannot read the file", r["preamble"].as<std::string>()));
    o.preamble.assign(std::istreambuf_iterator<char>(in), {});
    while (!o.preamble.empty() && o.preamble.back() == '\n') o.preamble.pop_back();
  }
  const ReportData data = collect_report(runs, names);
  const auto written = write_report(data, o);
  fmt::print("report of {} results files ({} methods, {} clutter levels) written to {}:", files.size(),
             data.methods.size(), data.levels.size(), o.out.string());
  for (const auto& w : written) fmt::print(" {}", w);
  fmt::print("\nopen {}/index.html\n", o.out.string());
  return 0;
}

}  // namespace storm::cli
