// Suite files (SCENARIOS.md, "Suites"): scenario x seed jobs and their criteria (loader.hpp).
#include <filesystem>
#include <regex>

#include <fmt/format.h>

#include "scenarios/loader.hpp"
#include "scenarios/yaml_reader.hpp"

namespace storm::scenarios {

namespace {

using detail::Reader;

// One criterion: a detector's metric at a distance, bounded, optionally against another job's
// scenario or versus another detector of the same job.
Criterion parse_criterion(const Reader& r, const YAML::Node& c, const std::string& cw,
                          const std::vector<std::string>& detectors) {
  r.only_keys(c, {"detector", "metric", "dist", "min", "max", "scoring", "against", "versus"}, cw);
  Criterion crit;
  crit.origin = r.at(c);
  const YAML::Node det = Reader::get(c, "detector"), met = Reader::get(c, "metric");
  if (!det) r.fail_at(c, cw + ".detector is required");
  if (!met) r.fail_at(c, cw + ".metric is required: precision, recall, f1, pos_err or ms_per_scan");
  crit.detector = r.choice(det, cw + ".detector", detectors);
  crit.metric = r.choice(met, cw + ".metric", {"precision", "recall", "f1", "pos_err", "ms_per_scan"});
  if (const auto d = Reader::get(c, "dist")) crit.dist = r.number(d, cw + ".dist", 0.0, 5.0, "m", true);
  if (crit.metric != "ms_per_scan" && !crit.dist)
    r.fail_at(c, fmt::format("{}: metric {} needs dist (the distance threshold in metres)", cw, crit.metric));
  if (const auto m = Reader::get(c, "min")) crit.min = r.number(m, cw + ".min", -1e9, 1e9, "");
  if (const auto m = Reader::get(c, "max")) crit.max = r.number(m, cw + ".max", -1e9, 1e9, "");
  if (!crit.min && !crit.max) r.fail_at(c, cw + ": give min and/or max");
  if (const auto how = Reader::get(c, "scoring")) crit.scoring = r.choice(how, cw + ".scoring", {"paper", "strict"});
  if (const auto a = Reader::get(c, "against")) {
    crit.against = r.string(a, cw + ".against");
    if (!std::regex_match(crit.against, std::regex("[a-z0-9_-]+")))
      r.fail_at(a, fmt::format("{}.against = '{}': a scenario name ([a-z0-9_-]+) of another job of the suite",
                               cw, crit.against.substr(0, 100)));
  }
  if (const auto v = Reader::get(c, "versus")) {
    crit.versus = r.choice(v, cw + ".versus", detectors);
    if (crit.versus == crit.detector)
      r.fail_at(v, fmt::format("{}.versus = '{}': another detector than {}.detector", cw, crit.versus, cw));
    if (!crit.against.empty())
      r.fail_at(v, fmt::format("{}: against and versus together: one difference per criterion", cw));
  }
  return crit;
}

// The suite's detectors: built-in names, or exec:PATH[:ARGS] (an external program, harness).
std::vector<std::string> parse_detectors(const Reader& r, const YAML::Node& d) {
  std::vector<std::string> out;
  r.require_sequence(d, "detectors");
  for (size_t i = 0; i < d.size(); ++i) {
    const std::string key = fmt::format("detectors[{}]", i);
    const std::string v = r.string(d[i], key);
    if (v.rfind("exec:", 0) == 0 && v.size() > 5) {
      out.push_back(v);
      continue;
    }
    auto allowed = known_detectors();
    allowed.push_back("exec:PATH[:ARGS]");
    out.push_back(r.choice(d[i], key, allowed));
  }
  return out;
}

// jobs[i]: its scenario (relative to the suite file's folder, which must exist) and criteria.
SuiteJob parse_job(const Reader& r, const YAML::Node& j, const std::string& where, const std::filesystem::path& dir,
                   const std::vector<std::string>& detectors) {
  r.only_keys(j, {"scenario", "criteria"}, where);
  SuiteJob job;
  job.origin = r.at(j);
  const YAML::Node sc = Reader::get(j, "scenario");
  if (!sc) r.fail_at(j, where + ".scenario is required (a path relative to the suite file)");
  job.scenario = r.string(sc, where + ".scenario");
  job.scenario_path = (dir / job.scenario).lexically_normal().string();
  std::error_code ec;  // a path the system refuses (too long, no permission) is an error of the file
  if (!std::filesystem::exists(job.scenario_path, ec))
    r.fail_at(sc, fmt::format("{}.scenario = '{}': no such file ({}){}", where, job.scenario.substr(0, 200),
                              job.scenario_path.substr(0, 200), ec ? ": " + ec.message() : ""));
  if (const auto cr = Reader::get(j, "criteria")) {
    r.require_sequence(cr, where + ".criteria");
    for (size_t k = 0; k < cr.size(); ++k)
      job.criteria.push_back(parse_criterion(r, cr[k], fmt::format("{}.criteria[{}]", where, k), detectors));
  }
  return job;
}

}  // namespace

SuiteSpec parse_suite(const std::string& text, const std::string& file) {
  const YAML::Node root = detail::parse_yaml(text, file);
  const Reader r(file);
  SuiteSpec s;
  s.file = file;
  r.only_keys(root, {"name", "description", "detectors", "seeds", "jobs"}, "the suite");
  const YAML::Node name = Reader::get(root, "name");
  if (!name) fail({file, 1}, "name is required");
  s.name = r.string(name, "name");
  if (const auto d = Reader::get(root, "detectors")) s.detectors = parse_detectors(r, d);
  if (const auto sd = Reader::get(root, "seeds")) {
    r.require_sequence(sd, "seeds");
    for (size_t i = 0; i < sd.size(); ++i)
      s.seeds.push_back(static_cast<uint64_t>(r.integer(sd[i], fmt::format("seeds[{}]", i), 0, INT64_MAX)));
  }
  const YAML::Node jobs = Reader::get(root, "jobs");
  if (!jobs) fail({file, 1}, "jobs is required: a list of {scenario, criteria}");
  r.require_sequence(jobs, "jobs");
  const auto dir = std::filesystem::path(file).parent_path();
  for (size_t i = 0; i < jobs.size(); ++i) s.jobs.push_back(parse_job(r, jobs[i], fmt::format("jobs[{}]", i), dir, s.detectors));
  return s;
}

SuiteSpec load_suite(const std::string& path) { return parse_suite(detail::read_text(path), path); }

bool is_suite_file(const std::string& path) {
  const YAML::Node root = detail::parse_yaml(detail::read_text(path), path);
  return static_cast<bool>(Reader::get(root, "jobs"));
}

}  // namespace storm::scenarios
