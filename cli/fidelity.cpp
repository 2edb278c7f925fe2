// storm fidelity: how close our tables come to the paper's (the paper suite, every cell beside the
// paper's value, the calibration's bounds), and with --reference how close our dynablox (or, with
// --original lvdot, our LV-DOT's LiDAR path) comes to the original's recorded detections on the
// worlds they were recorded in.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <fmt/format.h>
#include <cxxopts.hpp>

#include "cli/cli.hpp"
#include "cli/options.hpp"
#include "harness/external.hpp"
#include "reports/fidelity.hpp"
#include "reports/report.hpp"
#include "harness/results.hpp"
#include "harness/suite.hpp"
#include "cli/suite_flags.hpp"
#include "scenarios/loader.hpp"
#include "common/atomic_file.hpp"

namespace storm::cli {

using namespace harness;
using namespace reports;

namespace fs = std::filesystem;

namespace {

// An original whose detections were recorded on the paper suite, and ours that must give them.
struct Original {
  std::string name;      // --original
  std::string label;     // the recorded detections' method name
  std::string ours;      // our detector compared with it
  std::string worlds;    // scenarios/reference/...: the worlds it was run on
  std::string commit;    // ... as this project's commit made them
  bool per_job = false;  // bounds per job (else per scenario, seeds summed)
  double max_err = 0;    // bound on the position error's difference (0: none)
  double min_near = 0;   // share of frames whose detections lie within 0.1 m of the original's
};

const std::vector<Original>& originals() {
  static const std::vector<Original> o = {
      {"dynablox", "dynablox-original", "dynablox", "scenarios/reference", "e41f8a8", false, 0.02, 0},
      {"lvdot", "lvdot-original", "lvdot-lidar", "scenarios/reference/19269b7", "19269b7", true, 0, 0.90}};
  return o;
}

const Original& original(const std::string& name) {
  std::string allowed;
  for (const auto& o : originals()) {
    if (o.name == name) return o;
    allowed += (allowed.empty() ? "" : ", ") + o.name;
  }
  throw UsageError(fmt::format("--original '{}': allowed {}", name, allowed));
}

struct FrameAgreement {
  size_t same = 0, near = 0, frames = 0;  // same positions to 1 cm; within 0.1 m; either reported
  FrameAgreement& operator+=(const FrameAgreement& o) {
    same += o.same, near += o.near, frames += o.frames;
    return *this;
  }
};

// Frames where two detectors reported the same positions (to 1 cm, and within 0.1 m in the
// ground plane, each detection of either with one of the other's), over the frames where either
// reported something.
FrameAgreement same_frames(const fs::path& a, const fs::path& b) {
  const auto x = read_detections_csv(a.string()), y = read_detections_csv(b.string());
  std::map<long, std::vector<Eigen::Vector3d>> fa, fb;
  for (const auto& [stamp, tracks] : x->frames)
    for (const auto& t : tracks) fa[std::lround(stamp * 1000)].push_back(t.position);
  for (const auto& [stamp, tracks] : y->frames)
    for (const auto& t : tracks) fb[std::lround(stamp * 1000)].push_back(t.position);
  std::vector<long> keys;
  for (const auto& [k, v] : fa) keys.push_back(k);
  for (const auto& [k, v] : fb) keys.push_back(k);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  FrameAgreement out;
  out.frames = keys.size();
  const auto covered = [](const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
    for (const auto& u : from) {
      bool any = false;
      for (const auto& v : to) any = any || (u - v).head<2>().norm() <= 0.1;
      if (!any) return false;
    }
    return true;
  };
  for (const long k : keys) {
    auto p = fa[k], q = fb[k];
    const auto order = [](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
      return std::tie(u.x(), u.y(), u.z()) < std::tie(v.x(), v.y(), v.z());
    };
    std::sort(p.begin(), p.end(), order);
    std::sort(q.begin(), q.end(), order);
    bool eq = p.size() == q.size();
    for (size_t i = 0; eq && i < p.size(); ++i) eq = (p[i] - q[i]).norm() < 0.01;
    out.same += eq;
    out.near += p.size() == q.size() && covered(p, q) && covered(q, p);
  }
  return out;
}

// --reference: ours against the original, per scenario (seeds summed) or per job, both scorings.
int reference_report(const SuiteOutcome& s, const fs::path& out, const Original& orig) {
  struct Sum {
    std::map<std::string, std::array<Counts, kCurvePoints>> paper, strict;
    FrameAgreement agree;
  };
  std::vector<std::string> order;
  std::map<std::string, Sum> by;
  for (const auto& jo : s.jobs) {
    const std::string name = orig.per_job ? jo.job.id : jo.result.source.name;
    if (!by.count(name)) order.push_back(name);
    Sum& sum = by[name];
    for (const auto& d : jo.result.detectors)
      for (int k = 0; k < kCurvePoints; ++k) {
        sum.paper[d.name][static_cast<size_t>(k)] += d.curve[static_cast<size_t>(k)];
        sum.strict[d.name][static_cast<size_t>(k)] += d.strict_curve[static_cast<size_t>(k)];
      }
    const fs::path dir = out / "jobs" / jo.job.id / "detections";
    sum.agree += same_frames(dir / (orig.ours + ".csv"), dir / (file_name(orig.label) + ".csv"));
  }
  bool pass = true;
  std::string md =
      "| job | scoring | original P / R / err | ours P / R / err | difference | same frames (1 cm) | frames within 0.1 m |\n"
      "|---|---|---|---|---|---|---|\n";
  std::string bounds = "precision and recall within +-0.05";
  if (orig.max_err > 0) bounds += fmt::format(", position error within +-{:.2f} m", orig.max_err);
  if (orig.min_near > 0) bounds += fmt::format(", detections within 0.1 m in >= {:.0f} % of the frames", 100 * orig.min_near);
  fmt::print("\nOur {} against the original's detections ({}/, the worlds of {}), DistThresh 0.5 m, {}.\n"
             "Bounds: {}.\n\n",
             orig.ours, orig.worlds, orig.commit, orig.per_job ? "per job" : "seeds summed", bounds);
  fmt::print("{:<14} {:<7} {:>20} {:>20} {:>22} {:>12} {:>12}\n", "job", "scoring", "original P/R/err", "ours P/R/err",
             "diff P/R/err", "same frames", "within 0.1 m");
  for (const auto& name : order) {
    const Sum& sum = by.at(name);
    const auto share = [&](size_t n) {
      return sum.agree.frames ? 100.0 * static_cast<double>(n) / static_cast<double>(sum.agree.frames) : 100.0;
    };
    for (const char* sc : {"strict", "paper"}) {
      const auto& c = std::string(sc) == "paper" ? sum.paper : sum.strict;
      if (!c.count(orig.label) || !c.count(orig.ours)) continue;
      const Metrics o = metrics(c.at(orig.label)[static_cast<size_t>(kTableIdx[1])]);
      const Metrics m = metrics(c.at(orig.ours)[static_cast<size_t>(kTableIdx[1])]);
      const double dp = m.precision - o.precision, dr = m.recall - o.recall, de = m.pos_err - o.pos_err;
      bool ok = std::abs(dp) <= 0.05 + 1e-9 && std::abs(dr) <= 0.05 + 1e-9;
      if (orig.max_err > 0) ok = ok && std::abs(de) <= orig.max_err + 1e-9;
      if (orig.min_near > 0) ok = ok && share(sum.agree.near) >= 100 * orig.min_near - 1e-9;
      pass = pass && ok;
      fmt::print("{:<14} {:<7} {:>20} {:>20} {:>22} {:>12} {:>12}{}\n", name, sc,
                 fmt::format("{:.2f}/{:.2f}/{:.2f}", o.precision, o.recall, o.pos_err),
                 fmt::format("{:.2f}/{:.2f}/{:.2f}", m.precision, m.recall, m.pos_err),
                 fmt::format("{:+.2f}/{:+.2f}/{:+.3f}", dp, dr, de), fmt::format("{:.1f} %", share(sum.agree.same)),
                 fmt::format("{:.1f} %", share(sum.agree.near)), ok ? "" : "  OUT OF BOUNDS");
      md += fmt::format(
          "| {} | {} | {:.2f} / {:.2f} / {:.2f} | {:.2f} / {:.2f} / {:.2f} | {:+.2f} / {:+.2f} / {:+.3f} | {:.1f} % | {:.1f} % |\n",
          name, sc, o.precision, o.recall, o.pos_err, m.precision, m.recall, m.pos_err, dp, dr, de, share(sum.agree.same),
          share(sum.agree.near));
    }
  }
  fmt::print("\nBounds: {}\n", pass ? "every job within them" : "NOT met (rows marked)");
  common::write_file_atomic(out / "reference.md",
                            fmt::format("# Our {} against the original\n\nBounds: {}.\n\n", orig.ours, bounds) + md + "\n");
  fmt::print("written: {}\n", (out / "reference.md").string());
  return pass ? 0 : 1;
}

}  // namespace

// storm fidelity's options and help.
static VerbOptions fidelity_verb_options() {
  VerbOptions opts(
      "storm fidelity",
      "How close the simulator's tables come to the lab's: runs the paper suite (scenarios/suites/\n"
      "paper.yaml) and prints our recall at 0.5 m beside the paper's Tables I and II (reports/\n"
      "paper_tables.csv) per row and method, with the difference, each method's mean |difference|,\n"
      "and whether dynablox meets the calibration's bounds (every row within 0.07 of the paper's\n"
      "Dynablox, mean |difference| <= 0.05, precision >= 0.95). Writes fidelity.md and fidelity.json\n"
      "(every cell of the paper's tables beside ours) into --out. Exit 1 when the bounds do not hold.\n\n"
      "--reference instead runs our dynablox on the worlds the original Dynablox's detections were\n"
      "recorded in (scenarios/reference/) and compares with them frame by frame; with --original\n"
      "lvdot, our LV-DOT's LiDAR path (lvdot-lidar) against the original LV-DOT's (scenarios/\n"
      "reference/19269b7/), job by job: precision and recall within 0.05, and the same detections\n"
      "(within 0.1 m) in at least 90 % of the frames.\n\n"
      "examples:\n  storm fidelity --jobs 2 --out out/fidelity\n"
      "  storm fidelity --reference --jobs 2 --out out/fidelity-reference\n"
      "  storm fidelity --reference --original lvdot --jobs 2 --out out/fidelity-lvdot\n");
  auto add = opts.add();
  add_suite_flags(add);
  add("seeds", "comma-separated seeds (default 1,2,3)", cxxopts::value<std::string>()->default_value("1,2,3"));
  add("detector", "detectors, comma separated (default dynablox,storm-ng,lvdot-nc,lvdot)",
      cxxopts::value<std::string>()->default_value("dynablox,storm-ng,lvdot-nc,lvdot"));
  add("reference", "our dynablox against the original's recorded detections (scenarios/reference/)");
  add("original", "with --reference: dynablox or lvdot", cxxopts::value<std::string>()->default_value("dynablox"));
  return opts;
}

int cmd_fidelity(int argc, char** argv) {
  VerbOptions opts = fidelity_verb_options();
  const auto parsed = opts.parse(argc, argv);
  if (!parsed) return 0;
  const auto& r = *parsed;
  SuiteOptions o = suite_options(r);
  const bool reference = r.count("reference") > 0;
  if (r.count("original") && !reference) throw UsageError("--original: only with --reference");
  const Original& orig = original(r["original"].as<std::string>());
  if (o.out.empty()) o.out = reference ? "out/fidelity-reference" : "out/fidelity";
  scenarios::SuiteSpec suite;
  if (reference) {
    suite.name = "reference";
    suite.file = common::data_path(orig.worlds + "/README.md");
    suite.detectors = {orig.ours};
    for (const char* n : {"humans_04", "humans_16", "humans_21", "humans_31", "quad_00", "quad_11", "quad_26"}) {
      scenarios::SuiteJob j;
      j.scenario = std::string(n) + ".yaml";
      j.scenario_path = common::data_path(orig.worlds + "/" + n + ".yaml");
      suite.jobs.push_back(j);
    }
    const std::string dir = common::data_path(orig.worlds + "/" + orig.label);
    const std::string label = orig.label;
    o.job_detectors = [dir, label](const SuiteJobSpec& job) {
      const fs::path file = fs::path(dir) / (job.id + ".csv");
      if (!fs::exists(file))
        throw InputError(fmt::format("{}: no recorded detections of the original for job {} (they exist for seeds "
                                     "1, 2 and 3)",
                                     file.string(), job.id));
      DetectorSpec s;
      s.name = label;
      s.recorded = read_detections_csv(file.string());
      s.config_source = "recorded: " + file.string();
      return std::vector<DetectorSpec>{s};
    };
  } else {
    suite = scenarios::load_suite(common::data_path("scenarios/suites/paper.yaml"));
    const auto specs = detector_specs(r["detector"].as<std::string>(), SpecOptions{o.detector_config, {}, o.exec_timeout});
    o.exec_base = fs::current_path();
    suite.detectors.clear();
    for (const auto& sp : specs) suite.detectors.push_back(sp.name);
    for (auto& j : suite.jobs) j.criteria.clear();
  }
  suite.seeds = seeds_flag(r["seeds"].as<std::string>());
  if (reference)  // every job's recorded detections must be there before any job runs
    for (const auto& j : expand_suite(suite)) o.job_detectors(j);
  const SuiteOutcome s = run_suite(suite, o);
  int code = 0;
  const std::vector<RunResult> runs = finished_runs(s, code);
  if (code) return code;
  const ReportData data = collect_report(runs);
  const Fidelity f = compute_fidelity(data, read_paper_tables(paper_tables_file()));
  std::vector<FidelityBounds> b = calibration_bounds();
  if (reference) {
    b = {FidelityBounds{}};
    b[0].method = orig.label;
  }
  // Under --detector-config the fitted methods' rows measure those settings, not the calibration
  // (detector/configs/storm-ng-sensitive.yaml beside the lab's rows): say so above the table.
  const std::string settings =
      o.detector_config.empty() || reference
          ? std::string()
          : fmt::format("Detector settings from {} (--detector-config), not the shipped defaults: the rows of a "
                        "method it configures, fitted or predicted, measure those settings against the lab, and "
                        "their bounds are not the calibration's.\n\n",
                        o.detector_config);
  fmt::print("\n{}", settings);
  print_fidelity(stdout, f, b);
  common::write_file_atomic(o.out / "fidelity.md", "# Fidelity\n\n" + settings + fidelity_markdown(f, b));
  auto json = fidelity_json(f, b);
  if (!settings.empty()) json["detector_config"] = o.detector_config;
  common::write_file_atomic(o.out / "fidelity.json", json.dump(2) + "\n");
  fmt::print("written: {}, {}\n", (o.out / "fidelity.md").string(), (o.out / "fidelity.json").string());
  if (reference) return reference_report(s, o.out, orig);
  return bounds_pass(f, b) ? 0 : 1;
}

}  // namespace storm::cli
