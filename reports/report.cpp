#include "reports/report.hpp"
#include "reports/fidelity.hpp"
#include "reports/report_doc.hpp"
#include "reports/report_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <sys/wait.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/data_path.hpp"
#include "harness/errors.hpp"
#include "harness/result.hpp"
#include "common/atomic_file.hpp"

namespace storm::reports {

using report::Block;

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::vector<fs::path> find_results(const std::vector<std::string>& args) {
  std::vector<fs::path> out;
  for (const auto& a : args) {
    const fs::path p = a;
    if (fs::is_regular_file(p)) {
      out.push_back(p);
    } else if (fs::is_directory(p)) {
      if (fs::is_regular_file(p / "results.json")) {
        out.push_back(p / "results.json");
        continue;
      }
      std::vector<fs::path> found;
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file() && e.path().filename() == "results.json") found.push_back(e.path());
      if (found.empty())
        throw InputError(fmt::format("{}: no results.json in this folder or below (write them with storm run "
                                     "--out, storm suite --out or storm sweep --out)",
                                     a));
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else {
      throw InputError(fmt::format("{}: no such file or folder (expected results.json files or folders with them)", a));
    }
  }
  return out;
}

namespace {

void add_counts(std::array<Counts, kCurvePoints>& into, const std::array<Counts, kCurvePoints>& c) {
  for (size_t k = 0; k < into.size(); ++k) into[k] += c[k];
}

}  // namespace

ReportData collect_report(const std::vector<RunResult>& runs, const std::vector<std::string>& files) {
  ReportData d;
  d.inputs = files;
  for (const auto& r : runs) {
    if (!r.version.empty()) d.versions.insert(r.version);
    if (!r.command.empty()) d.commands.insert(r.command);
    for (const auto& det : r.detectors) {
      if (std::find(d.methods.begin(), d.methods.end(), det.name) == d.methods.end()) d.methods.push_back(det.name);
      const MethodSetup setup{det.name, det.config_source, det.config_text, det.model_file, det.model_sha256};
      if (std::none_of(d.setups.begin(), d.setups.end(), [&](const MethodSetup& s) {
            return s.name == setup.name && s.config_source == setup.config_source &&
                   s.config_text == setup.config_text && s.model_sha256 == setup.model_sha256;
          }))
        d.setups.push_back(setup);
      auto& t = d.times[det.name];
      t.preprocess += det.ms_preprocess, t.mos += det.ms_mos, t.clustering += det.ms_clustering;
      t.fusion += det.ms_fusion, t.total += det.ms_total, t.gridnet += det.ms_gridnet;
      ++t.runs;
    }
    if (!r.has_truth) {
      ++d.unscored;
      continue;
    }
    const std::string key = r.source.file.empty() ? r.source.name : r.source.file;
    auto level = std::find_if(d.levels.begin(), d.levels.end(), [&](const LevelResult& l) { return l.scenario == key; });
    if (level == d.levels.end()) {
      LevelResult l;
      l.scenario = key;
      l.name = r.source.name;
      l.obstacles = r.source.obstacles;
      l.actors = r.source.actors;
      l.platform = r.source.platform;
      l.odometry = r.source.odometry;
      if (l.actors.empty()) l.actors = "objects";
      d.levels.push_back(l);
      level = d.levels.end() - 1;
    }
    if (r.source.seed) level->seeds.push_back(*r.source.seed);
    const size_t run_index = static_cast<size_t>(&r - runs.data());
    for (const auto& det : r.detectors) {
      for (const auto& [c, n] : det.fn_causes) d.miss_causes[det.name][c] += n;
      for (const auto& [c, n] : det.fp_causes) d.false_positive_causes[det.name][c] += n;
      for (const auto& e : det.episodes) {
        ReportData::EpisodeRef ref;
        ref.method = det.name;
        ref.scenario_file = r.source.file;
        ref.seed = r.source.seed;
        ref.input = run_index < files.size() ? files[run_index] : "";
        ref.job = ref.input.empty() ? r.source.name : fs::path(ref.input).parent_path().filename().string();
        ref.episode = e;
        d.episodes.push_back(ref);
      }
      add_counts(level->counts[det.name], det.curve);
      add_counts(d.curves[det.name], det.curve);
      auto& bd = d.breakdowns[det.name];
      for (const auto& [attr, bins] : det.breakdown) {
        auto& into = bd[attr];
        for (const auto& [bin, c] : bins) {
          const std::string& label = bin;  // a structured binding cannot be captured in C++17 (clang)
          auto it = std::find_if(into.begin(), into.end(), [&](const auto& e) { return e.first == label; });
          if (it == into.end()) it = into.insert(into.end(), {bin, BinCounts{}});
          it->second.truth += c.truth;
          for (size_t j = 0; j < 3; ++j) it->second.found[j] += c.found[j];
        }
      }
    }
  }
  std::stable_sort(d.episodes.begin(), d.episodes.end(), [](const auto& a, const auto& b) {
    return a.episode.frames > b.episode.frames;
  });
  if (d.episodes.size() > ReportData::kEpisodes) d.episodes.resize(ReportData::kEpisodes);
  for (auto& [name, t] : d.times) {
    const double n = static_cast<double>(std::max<size_t>(1, t.runs));
    t.preprocess /= n, t.mos /= n, t.clustering /= n, t.fusion /= n, t.total /= n, t.gridnet /= n;
  }
  // Group by actors (first met), each group by obstacles; the stable sort keeps the seeds' order.
  std::vector<std::string> groups;
  for (const auto& l : d.levels)
    if (std::find(groups.begin(), groups.end(), l.actors) == groups.end()) groups.push_back(l.actors);
  std::stable_sort(d.levels.begin(), d.levels.end(), [&](const LevelResult& a, const LevelResult& b) {
    const auto ga = std::find(groups.begin(), groups.end(), a.actors) - groups.begin();
    const auto gb = std::find(groups.begin(), groups.end(), b.actors) - groups.begin();
    return ga != gb ? ga < gb : a.obstacles < b.obstacles;
  });
  return d;
}

std::vector<std::array<TableCell, 12>> rank_table(const std::vector<std::array<Metrics, 3>>& rows) {
  std::vector<std::array<TableCell, 12>> out(rows.size());
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t j = 0; j < 3; ++j) {
      const Metrics& m = rows[r][j];
      const double v[4] = {m.precision, m.recall, m.f1, m.pos_err};
      for (size_t c = 0; c < 4; ++c) {
        TableCell& cell = out[r][j * 4 + c];
        cell.value = v[c];
        cell.valid = c < 3 || m.tp > 0;
      }
    }
  if (rows.size() < 2) return out;
  for (size_t col = 0; col < 12; ++col) {
    const bool lower_better = col % 4 == 3;
    std::vector<long> distinct;
    for (const auto& row : out)
      if (row[col].valid) distinct.push_back(std::lround(row[col].value * 100));
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    if (!lower_better) std::reverse(distinct.begin(), distinct.end());
    for (auto& row : out) {
      if (!row[col].valid) continue;
      const long v = std::lround(row[col].value * 100);
      if (!distinct.empty() && v == distinct[0]) row[col].rank = 1;
      else if (distinct.size() > 1 && v == distinct[1]) row[col].rank = 2;
    }
  }
  return out;
}

namespace {

std::string cell_text(const TableCell& c) {
  if (!c.valid) return "-";
  const std::string v = fmt::format("{:.2f}", c.value);
  return c.rank == 1 ? "**" + v + "**" : c.rank == 2 ? "_" + v + "_" : v;
}

std::string roman(int n) { return n == 1 ? "I" : n == 2 ? "II" : n == 3 ? "III" : std::to_string(n); }

json curve_json(const std::array<Counts, kCurvePoints>& c) {
  json p = json::array(), r = json::array(), f = json::array(), e = json::array();
  for (const auto& x : c) {
    const Metrics m = metrics(x);
    p.push_back(m.precision), r.push_back(m.recall), f.push_back(m.f1);
    e.push_back(m.tp ? json(m.pos_err) : json(nullptr));
  }
  return {{"precision", p}, {"recall", r}, {"f1", f}, {"pos_err", e}};
}

/// The figures' data (reports/plots.py's schema).
json plot_data(const ReportData& d) {
  std::vector<PaperCell> paper;
  try {
    paper = read_paper_tables(paper_tables_file());
  } catch (const InputError&) {
  }
  json j;
  j["methods"] = d.methods;
  json curves;
  json dist = json::array();
  for (int k = 0; k < kCurvePoints; ++k) dist.push_back(curve_threshold(k));
  curves["dist"] = dist;
  for (const auto& m : d.methods) {
    const auto it = d.curves.find(m);
    curves[m] = curve_json(it == d.curves.end() ? std::array<Counts, kCurvePoints>{} : it->second);
  }
  j["curves"] = curves;
  json clutter = json::array();
  for (size_t i = 0; i < d.levels.size();) {
    const std::string actors = d.levels[i].actors;
    json obstacles = json::array();
    std::map<std::string, json> recall;
    for (; i < d.levels.size() && d.levels[i].actors == actors; ++i) {
      if (d.levels[i].obstacles < 0) continue;
      obstacles.push_back(d.levels[i].obstacles);
      for (const auto& m : d.methods) {
        const auto it = d.levels[i].counts.find(m);
        recall[m].push_back(it == d.levels[i].counts.end() ? json(nullptr)
                                                           : json(metrics(it->second[kTableIdx[1]]).recall));
      }
    }
    if (obstacles.size() < 2) continue;  // one level is no curve
    json g = {{"actors", actors}, {"dist", kTableDist[1]}, {"obstacles", obstacles}};
    json rj;
    for (const auto& m : d.methods) rj[m] = recall[m];
    g["recall"] = rj;
    // The paper's points for the same methods (reports/paper_tables.csv), where it has them.
    json pj = json::object();
    for (const auto& c : paper)
      if (c.kind == actors && std::abs(c.dist - kTableDist[1]) < 1e-9)
        for (const auto& m : d.methods)
          if (paper_method(m) == c.method) {
            if (!pj.contains(m)) pj[m] = json::array();
            pj[m].push_back({c.obstacles, c.recall});
          }
    g["paper"] = pj;
    clutter.push_back(g);
  }
  j["clutter"] = clutter;
  json bd = json::object();
  for (const char* attr : {"visibility", "proximity", "speed", "kind", "sensor_speed"}) {
    std::vector<std::string> bins;
    std::vector<size_t> truth;
    for (const auto& m : d.methods) {
      const auto it = d.breakdowns.find(m);
      if (it == d.breakdowns.end() || !it->second.count(attr)) continue;
      for (const auto& [bin, c] : it->second.at(attr))
        if (std::find(bins.begin(), bins.end(), bin) == bins.end()) bins.push_back(bin), truth.push_back(c.truth);
    }
    if (bins.empty()) continue;
    json rj;
    for (const auto& m : d.methods) {
      json arr = json::array();
      for (const auto& bin : bins) {
        std::optional<double> v;
        if (const auto it = d.breakdowns.find(m); it != d.breakdowns.end() && it->second.count(attr))
          for (const auto& [b, c] : it->second.at(attr))
            if (b == bin && c.truth) v = static_cast<double>(c.found[1]) / static_cast<double>(c.truth);
        arr.push_back(v ? json(*v) : json(nullptr));
      }
      rj[m] = arr;
    }
    bd[attr] = {{"dist", kTableDist[1]}, {"bins", bins}, {"truth", truth}, {"recall", rj}};
  }
  j["breakdowns"] = bd;
  json causes = json::object();
  for (const auto& m : d.methods) {
    json misses, fps;
    for (const auto& c : miss_causes()) {
      const auto it = d.miss_causes.find(m);
      misses[c] = it == d.miss_causes.end() || !it->second.count(c) ? 0 : it->second.at(c);
    }
    for (const auto& c : false_positive_causes()) {
      const auto it = d.false_positive_causes.find(m);
      fps[c] = it == d.false_positive_causes.end() || !it->second.count(c) ? 0 : it->second.at(c);
    }
    causes[m] = {{"misses", misses}, {"false_positives", fps}};
  }
  j["causes"] = causes;
  return j;
}

std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (const char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

/// Runs plots.py; returns (file, caption) per figure.
std::vector<std::pair<std::string, std::string>> run_plots(const ReportOptions& o, const fs::path& data) {
  std::string python = o.python;
  if (python.empty()) python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string script = o.plots_script;
  if (script.empty()) script = common::data_path("reports/plots.py");
  const std::string cmd = fmt::format("{} {} {} {}", shell_quote(python), shell_quote(script),
                                      shell_quote(data.string()), shell_quote(o.out.string()));
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error(fmt::format("cannot run {}", cmd));
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int st = pclose(p);
  if (st != 0)
    throw std::runtime_error(fmt::format(
        "{} failed (exit {}): the figures need python3 and python3-matplotlib (scripts/setup.sh installs them)",
        cmd, WIFEXITED(st) ? WEXITSTATUS(st) : -1));
  std::vector<std::pair<std::string, std::string>> figs;
  size_t a = 0;
  for (size_t b; (b = out.find('\n', a)) != std::string::npos; a = b + 1) {
    const std::string line = out.substr(a, b - a);
    const size_t tab = line.find('\t');
    if (tab != std::string::npos) figs.emplace_back(line.substr(0, tab), line.substr(tab + 1));
  }
  return figs;
}

}  // namespace

std::vector<std::string> write_report(const ReportData& d, const ReportOptions& o) {
  common::ensure_writable_dir(o.out);
  const json data = plot_data(d);
  common::write_file_atomic(o.out / "report.json", data.dump(2) + "\n");
  const auto figs = run_plots(o, o.out / "report.json");
  const auto fig = [&](const std::string& file) -> std::optional<Block> {
    for (const auto& [f, caption] : figs)
      if (f == file) {
        Block b = Block::make(Block::image, caption);
        b.file = f;
        return b;
      }
    return std::nullopt;
  };
  std::vector<Block> doc;
  const auto heading = [&](int level, const std::string& t) { doc.push_back(Block::make(Block::heading, t, level)); };
  const auto text = [&](const std::string& t) { doc.push_back(Block::make(Block::text, t)); };
  heading(1, o.title);
  if (!o.preamble.empty()) text(o.preamble);
  text(fmt::format("From {} results file{} ({} scored against ground truth{}). Precision, recall and F1 are "
                   "over all scored frames of a level, summed over its seeds; position error (m) is the mean "
                   "distance of the true positives. **Bold**: best in its column, _italic_: second best.",
                   d.inputs.size(), d.inputs.size() == 1 ? "" : "s", d.inputs.size() - d.unscored,
                   d.unscored ? fmt::format("; {} without truth left out of the tables", d.unscored) : ""));
  // Tables I, II, ...: one per actor group, one sub-table per clutter level.
  int table = 0;
  std::vector<std::string> header = {"Method"};
  for (double dist : kTableDist)
    for (const char* c : {"P", "R", "F1", "PosErr"}) header.push_back(fmt::format("{} @{:.2f}", c, dist));
  for (size_t i = 0; i < d.levels.size();) {
    const std::string actors = d.levels[i].actors;
    heading(2, fmt::format("Table {}: {} among static obstacles", roman(++table), actors));
    for (; i < d.levels.size() && d.levels[i].actors == actors; ++i) {
      const LevelResult& l = d.levels[i];
      std::string seeds;
      for (const auto s : l.seeds) seeds += (seeds.empty() ? "" : ",") + std::to_string(s);
      const bool moving = l.platform != "static" || l.odometry != "exact";
      heading(3, l.obstacles >= 0 ? fmt::format("{} obstacles{}", l.obstacles, moving ? ", " + l.name : "")
                                  : l.name);
      text(fmt::format("`{}`{}; sensor {}, {} odometry", l.scenario, seeds.empty() ? "" : ", seeds " + seeds,
                       l.platform == "static" ? "at rest" : l.platform, l.odometry));
      std::vector<std::string> names;
      std::vector<std::array<Metrics, 3>> m;
      for (const auto& name : d.methods) {
        const auto it = l.counts.find(name);
        if (it == l.counts.end()) continue;
        names.push_back(name);
        std::array<Metrics, 3> row;
        for (size_t t = 0; t < 3; ++t) row[t] = metrics(it->second[static_cast<size_t>(kTableIdx[t])]);
        m.push_back(row);
      }
      const auto ranked = rank_table(m);
      Block t = Block::make_table(header);
      for (size_t r = 0; r < names.size(); ++r) {
        std::vector<std::string> cells = {names[r]};
        for (const auto& c : ranked[r]) cells.push_back(cell_text(c));
        t.rows.push_back(cells);
      }
      doc.push_back(t);
    }
  }
  report::fidelity_section(d, doc, fig);
  heading(2, "Metrics against DistThresh");
  if (auto f = fig("curves.png")) doc.push_back(*f);
  if (auto f = fig("clutter.png"); f && std::none_of(doc.begin(), doc.end(), [](const Block& b) {
        return b.kind == Block::image && b.file == "clutter.png";
      })) {
    heading(2, "Recall against clutter");
    doc.push_back(*f);
  }
  heading(2, "Recall by visibility, proximity, speed, kind and the sensor's own speed");
  for (const char* f : {"breakdown_visibility.png", "breakdown_proximity.png", "breakdown_speed.png",
                        "breakdown_kind.png", "breakdown_sensor_speed.png"})
    if (auto b = fig(f)) doc.push_back(*b);
  report::causes_section(d, o, doc, fig);
  heading(2, fmt::format("Table {}: runtime, ms per scan", roman(++table)));
  text("Mean over all results files (every frame, burn-in included) on the machine that produced them. "
       "Total is the wall time of the detector's `process()` per scan; for `storm`, GridNet runs in its own "
       "thread beside the OGM pipeline (its row), and Fusion includes any wait for it.");
  Block rt = Block::make_table({"Method", "Pre-process", "MOS", "Clustering", "Fusion", "Total"});
  for (const auto& name : d.methods) {
    const auto& t = d.times.at(name);
    rt.rows.push_back({name, fmt::format("{:.2f}", t.preprocess), fmt::format("{:.2f}", t.mos),
                       fmt::format("{:.2f}", t.clustering), fmt::format("{:.2f}", t.fusion),
                       fmt::format("{:.2f}", t.total)});
    if (t.gridnet > 0)
      rt.rows.push_back({"  GridNet (" + name + ")", "-", fmt::format("{:.2f}", t.gridnet), "-", "-",
                         fmt::format("{:.2f}", t.gridnet)});
  }
  doc.push_back(rt);
  heading(2, "What produced it");
  std::string versions;
  for (const auto& v : d.versions) versions += (versions.empty() ? "" : ", ") + v;
  text("storm-sil version " + (versions.empty() ? std::string("(not recorded)") : versions) + ".");
  Block setup = Block::make_table({"Method", "Configuration", "Model", "SHA-256"});
  setup.numeric = false;
  for (const auto& s : d.setups)
    setup.rows.push_back({s.name, "`" + s.config_source + "`", s.model_file.empty() ? "-" : "`" + s.model_file + "`",
                          s.model_sha256.empty() ? "-" : "`" + s.model_sha256 + "`"});
  doc.push_back(setup);
  for (const auto& s : d.setups)
    if (!s.config_text.empty()) {
      text(fmt::format("`{}` for {} (overrides of the defaults, detector/README.md):", s.config_source, s.name));
      doc.push_back(Block::make(Block::code, s.config_text));
    }
  if (!d.commands.empty()) {
    text("Command lines:");
    std::string c;
    for (const auto& x : d.commands) c += x + "\n";
    doc.push_back(Block::make(Block::code, c));
  }
  if (!d.inputs.empty()) {
    text("Results files:");
    std::string c;
    for (const auto& x : d.inputs) c += x + "\n";
    doc.push_back(Block::make(Block::code, c));
  }
  common::write_file_atomic(o.out / "README.md", markdown(doc));
  common::write_file_atomic(o.out / "index.html", html(doc, o.title));
  std::vector<std::string> written = {"README.md", "index.html", "report.json"};
  for (const auto& [f, c] : figs) written.push_back(f);
  return written;
}

}  // namespace storm::reports
