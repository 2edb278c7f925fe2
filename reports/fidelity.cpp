#include "reports/fidelity.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/data_path.hpp"
#include "harness/errors.hpp"

namespace storm::reports {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

double number(const std::string& s, const std::filesystem::path& file, int line, const char* what) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(fmt::format("{}:{}: {} = '{}': expected a number", file.string(), line, what, s));
}

const char* kind_label(const std::string& kind) { return kind == "human" ? "people" : "quadcopter"; }

}  // namespace

std::string paper_tables_file() { return common::data_path("reports/paper_tables.csv"); }

std::vector<PaperCell> read_paper_tables(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot read the paper's tables", file.string()));
  std::vector<PaperCell> out;
  std::string line;
  int n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const auto f = split(line);
    if (!header) {
      if (line != "table,kind,obstacles,method,dist,precision,recall,f1,pos_err,line")
        throw InputError(fmt::format("{}:{}: expected the header table,kind,obstacles,method,dist,precision,"
                                     "recall,f1,pos_err,line",
                                     file.string(), n));
      header = true;
      continue;
    }
    if (f.size() != 10)
      throw InputError(fmt::format("{}:{}: {} fields, expected 10", file.string(), n, f.size()));
    PaperCell c;
    c.table = f[0];
    c.kind = f[1];
    c.obstacles = static_cast<int>(number(f[2], file, n, "obstacles"));
    c.method = f[3];
    c.dist = number(f[4], file, n, "dist");
    c.precision = number(f[5], file, n, "precision");
    c.recall = number(f[6], file, n, "recall");
    c.f1 = number(f[7], file, n, "f1");
    c.pos_err = number(f[8], file, n, "pos_err");
    c.line = static_cast<int>(number(f[9], file, n, "line"));
    out.push_back(c);
  }
  if (out.empty()) throw InputError(fmt::format("{}: no rows", file.string()));
  return out;
}

const char* calibration_note() {
  return "Fitted: the worlds to Dynablox's rows and LV-DOT NC's people rows (scenarios/README.md, \"Calibration "
         "against the lab\"), STORM NG's open parameters to its rows (detector/README.md); predicted: lvdot "
         "(LV-DOT with YOLO) and storm (STORM NG + GridNet), nothing of theirs fitted.";
}

const char* fit_role(const std::string& method) {
  const std::string pm = paper_method(method);
  if (pm == "dynablox" || pm == "lvdot-nc" || pm == "storm-ng") return "fitted";
  if (pm == "storm" || pm == "lvdot") return "predicted";
  return "";
}

std::string paper_method(const std::string& name) {
  for (const char* m : {"storm", "storm-ng", "dynablox", "lvdot", "lvdot-nc"})
    if (name == m) return name;
  if (name == "dynablox-original") return "dynablox";
  // LV-DOT's LiDAR path (ours and the original's recorded one) beside the paper's LV-DOT NC.
  if (name == "lvdot-original" || name == "lvdot-lidar") return "lvdot-nc";
  return "";
}

Fidelity compute_fidelity(const ReportData& data, std::vector<PaperCell> cells) {
  Fidelity f;
  f.methods = data.methods;
  f.cells = std::move(cells);
  for (const auto& l : data.levels) {
    FidelityRow row;
    row.level = &l;
    row.kind = l.actors == "quadcopter" ? "quadcopter" : l.actors == "human" ? "human" : l.actors;
    row.obstacles = l.obstacles;
    for (const auto& m : f.methods) {
      const auto it = l.counts.find(m);
      if (it == l.counts.end()) continue;
      std::array<Metrics, 3> ours;
      for (size_t t = 0; t < 3; ++t) ours[t] = metrics(it->second[static_cast<size_t>(kTableIdx[t])]);
      row.ours[m] = ours;
      const std::string pm = paper_method(m);
      std::array<const PaperCell*, 3> p{nullptr, nullptr, nullptr};
      for (const auto& c : f.cells)
        for (size_t t = 0; t < 3; ++t)
          if (c.kind == row.kind && c.obstacles == row.obstacles && c.method == pm &&
              std::abs(c.dist - kTableDist[t]) < 1e-9)
            p[t] = &c;
      if (p[0] || p[1] || p[2]) row.paper[m] = p;
      if (const auto in = l.per_input.find(m); in != l.per_input.end() && !in->second.empty()) {
        double lo = 1, hi = 0;
        for (const auto& c : in->second) {
          const double r = metrics(c).recall;
          lo = std::min(lo, r);
          hi = std::max(hi, r);
        }
        row.spread[m] = {lo, hi};
      }
    }
    f.rows.push_back(std::move(row));
  }
  for (const auto& m : f.methods) {
    double sum = 0;
    size_t n = 0;
    for (const auto& r : f.rows) {
      const auto p = r.paper.find(m);
      if (p == r.paper.end() || !p->second[1]) continue;
      sum += std::abs(r.ours.at(m)[1].recall - p->second[1]->recall);
      ++n;
    }
    if (n) f.merit[m] = {sum / static_cast<double>(n), n};
  }
  return f;
}

BoundsCheck check_bounds(const Fidelity& f, const FidelityBounds& b) {
  BoundsCheck c;
  c.precision_required = b.precision_required;
  double sum = 0;
  for (const auto& r : f.rows) {
    if (!b.kind.empty() && r.kind != b.kind) continue;
    const auto p = r.paper.find(b.method);
    if (p == r.paper.end() || !p->second[1]) continue;
    ++c.rows;
    const Metrics& m = r.ours.at(b.method)[1];
    const double diff = std::abs(m.recall - p->second[1]->recall);
    sum += diff;
    c.rows_ok = c.rows_ok && diff <= b.row + 1e-9;
    c.precision_ok = c.precision_ok && (b.precision_within >= 0
                                            ? std::abs(m.precision - p->second[1]->precision) <= b.precision_within + 1e-9
                                            : m.precision >= b.precision - 1e-9);
  }
  c.mean = c.rows ? sum / static_cast<double>(c.rows) : 0;
  c.mean_ok = c.rows > 0 && c.mean <= b.mean + 1e-9;
  return c;
}

std::vector<FidelityBounds> calibration_bounds() {
  // dynablox: the defaults. lvdot-nc: its people rows (no LV-DOT quadcopter row in the paper), its
  // precision within 0.10 reported, not a gate (not reached). storm-ng: precision >= 0.98, the
  // paper's lowest. storm: predicted, issue 35's out-of-sample test, never a gate (0.97: the lab's lowest).
  return {FidelityBounds{}, FidelityBounds{"lvdot-nc", 0.07, 0.05, 0.95, "human", 0.10, false, true},
          FidelityBounds{"storm-ng", 0.07, 0.05, 0.98, "", -1, true, true},
          FidelityBounds{"storm", 0.07, 0.05, 0.97, "", -1, true, false}};
}

bool bounds_pass(const Fidelity& f, const std::vector<FidelityBounds>& bounds) {
  size_t checked = 0;
  for (const auto& b : bounds) {
    if (!b.gate) continue;
    const BoundsCheck c = check_bounds(f, b);
    if (!c.rows) continue;
    ++checked;
    if (!c.pass()) return false;
  }
  return checked > 0;
}

std::string bounds_verdict(const Fidelity& f, const FidelityBounds& b, const std::string& no) {
  const BoundsCheck c = check_bounds(f, b);
  if (!c.rows) return "";
  const std::string precision =
      b.precision_within >= 0 ? fmt::format("precision within {:.2f} of the paper's on every row", b.precision_within)
                              : fmt::format("precision >= {:.2f} on every row", b.precision);
  const auto yes = [&](bool ok) { return ok ? std::string("yes") : no; };
  return fmt::format(
      "{} ({} against the paper's {}, {} {}rows): every row within +-{:.2f} of its recall at 0.5 m: {}; mean "
      "|difference| {:.3f} <= {:.2f}: {}; {}: {}{}.",
      b.gate ? "Bounds" : "Prediction, not fitted and not a gate", b.method, paper_method(b.method), c.rows,
      b.kind.empty() ? "" : (b.kind == "human" ? "people " : b.kind + " "),
      b.row, yes(c.rows_ok), c.mean, b.mean, yes(c.mean_ok), precision, yes(c.precision_ok),
      c.precision_required || c.precision_ok ? "" : " (reported, not a gate: not reached)");
}

std::string method_label(const std::string& m) {
  const char* role = fit_role(m);
  return *role ? fmt::format("{} ({})", m, role) : m;
}

std::string spread_cell(const FidelityRow& r, const std::string& m) {
  const auto s = r.spread.find(m);
  return s == r.spread.end() ? "-" : fmt::format("{:.2f}-{:.2f}", s->second.first, s->second.second);
}

namespace {

std::string row_label(const FidelityRow& r) { return fmt::format("{}, {} obstacles", kind_label(r.kind), r.obstacles); }

std::string verdicts(const Fidelity& f, const std::vector<FidelityBounds>& bounds, const char* sep) {
  std::string s;
  for (const auto& b : bounds) {
    const std::string v = bounds_verdict(f, b);
    if (!v.empty()) s += (s.empty() ? "" : sep) + v;
  }
  return s.empty() ? "Bounds: no fitted method has a paper row to compare with." : s;
}

}  // namespace

void print_fidelity(std::FILE* out, const Fidelity& f, const std::vector<FidelityBounds>& bounds) {
  fmt::print(out, "Fidelity: recall at DistThresh 0.5 m (the paper's scoring) beside the paper's Tables I and II\n{}\n\n",
             calibration_note());
  const auto width = [&](const std::string& m) { return f.merit.count(m) ? size_t{22} : std::max<size_t>(6, method_label(m).size()); };
  fmt::print(out, "{:<26}", "row");
  for (const auto& m : f.methods) fmt::print(out, " | {:>{}}", method_label(m), width(m));
  fmt::print(out, "\n{:<26}", "");
  for (const auto& m : f.methods) {
    if (f.merit.count(m))
      fmt::print(out, " | {:>6} {:>6} {:>7}", "ours", "paper", "diff");
    else
      fmt::print(out, " | {:>{}}", "ours", width(m));
  }
  fmt::print(out, "\n");
  for (const auto& r : f.rows) {
    fmt::print(out, "{:<26}", row_label(r));
    for (const auto& m : f.methods) {
      const auto o = r.ours.find(m);
      const std::string ours = o == r.ours.end() ? "-" : fmt::format("{:.2f}", o->second[1].recall);
      if (!f.merit.count(m)) {
        fmt::print(out, " | {:>{}}", ours, width(m));
        continue;
      }
      const auto p = r.paper.find(m);
      if (p == r.paper.end() || !p->second[1] || o == r.ours.end()) {
        fmt::print(out, " | {:>6} {:>6} {:>7}", ours, "-", "");
      } else {
        fmt::print(out, " | {:>6} {:>6.2f} {:>+7.2f}", ours, p->second[1]->recall,
                   o->second[1].recall - p->second[1]->recall);
      }
    }
    fmt::print(out, "\n");
  }
  fmt::print(out, "{:<26}", "mean |diff| (rows)");
  for (const auto& m : f.methods) {
    const auto it = f.merit.find(m);
    if (it == f.merit.end())
      fmt::print(out, " | {:>{}}", "", width(m));
    else
      fmt::print(out, " | {:>14} {:>7}", fmt::format("({})", it->second.second), fmt::format("{:.3f}", it->second.first));
  }
  // One seed is one room and one set of walks: the range of single seeds' recall per row.
  bool seeds = false;
  for (const auto& r : f.rows)
    for (const auto& [m, sp] : r.spread) seeds |= r.level && r.level->per_input.at(m).size() > 1;
  if (seeds) {
    fmt::print(out, "\n\nSeed to seed: the lowest and highest recall at 0.5 m of one seed\n{:<26}", "row");
    for (const auto& m : f.methods) fmt::print(out, " | {:>{}}", m, std::max<size_t>(9, m.size()));
    fmt::print(out, "\n");
    for (const auto& r : f.rows) {
      fmt::print(out, "{:<26}", row_label(r));
      for (const auto& m : f.methods) fmt::print(out, " | {:>{}}", spread_cell(r, m), std::max<size_t>(9, m.size()));
      fmt::print(out, "\n");
    }
  }
  fmt::print(out, "\n\n{}\n", verdicts(f, bounds, "\n"));
}

std::string fidelity_markdown(const Fidelity& f, const std::vector<FidelityBounds>& bounds) {
  std::string s;
  s += "Recall at DistThresh 0.5 m (the paper's scoring) beside the paper's Tables I and II "
       "(`reports/paper_tables.csv`); diff = ours - paper; seeds: the lowest and highest recall of one seed. " +
       std::string(calibration_note()) + "\n\n| row |";
  std::string rule = "|---|";
  for (const auto& m : f.methods) {
    if (f.merit.count(m)) {
      s += fmt::format(" {} | seeds | paper | diff |", method_label(m));
      rule += "---|---|---|---|";
    } else {
      s += fmt::format(" {} | seeds |", method_label(m));
      rule += "---|---|";
    }
  }
  s += "\n" + rule + "\n";
  for (const auto& r : f.rows) {
    s += "| " + row_label(r) + " |";
    for (const auto& m : f.methods) {
      const auto o = r.ours.find(m);
      const std::string ours = o == r.ours.end() ? "-" : fmt::format("{:.2f}", o->second[1].recall);
      if (!f.merit.count(m)) {
        s += " " + ours + " | " + spread_cell(r, m) + " |";
        continue;
      }
      const auto p = r.paper.find(m);
      if (p == r.paper.end() || !p->second[1] || o == r.ours.end())
        s += fmt::format(" {} | {} | - | |", ours, spread_cell(r, m));
      else
        s += fmt::format(" {} | {} | {:.2f} | {:+.2f} |", ours, spread_cell(r, m), p->second[1]->recall,
                         o->second[1].recall - p->second[1]->recall);
    }
    s += "\n";
  }
  s += "| **mean \\|diff\\|** |";
  for (const auto& m : f.methods) {
    const auto it = f.merit.find(m);
    s += it == f.merit.end() ? " | |"
                             : fmt::format(" | | | **{:.3f}** ({} rows) |", it->second.first, it->second.second);
  }
  s += "\n\n" + verdicts(f, bounds, "\n\n") + "\n\n";
  // Every cell of the paper's tables beside ours.
  s += "Every cell: ours (paper, difference); precision, recall, F1 and position error (m) at "
       "DistThresh 0.75 / 0.5 / 0.25 m.\n\n";
  for (const auto& r : f.rows) {
    if (r.paper.empty()) continue;
    s += fmt::format("**{}** ({}, Table {})\n\n| method | DistThresh | precision | recall | F1 | pos err |\n"
                     "|---|---|---|---|---|---|\n",
                     row_label(r), r.level ? r.level->scenario : "", r.kind == "human" ? "I" : "II");
    for (const auto& [m, cells] : r.paper)
      for (size_t t = 0; t < 3; ++t) {
        if (!cells[t]) continue;
        const Metrics& o = r.ours.at(m)[t];
        const PaperCell& p = *cells[t];
        const auto cell = [](double ours, double paper) { return fmt::format("{:.2f} ({:.2f}, {:+.2f})", ours, paper, ours - paper); };
        s += fmt::format("| {} | {:.2f} | {} | {} | {} | {} |\n", m, kTableDist[t], cell(o.precision, p.precision),
                         cell(o.recall, p.recall), cell(o.f1, p.f1), cell(o.pos_err, p.pos_err));
      }
    s += "\n";
  }
  return s;
}

nlohmann::ordered_json fidelity_json(const Fidelity& f, const std::vector<FidelityBounds>& bounds) {
  nlohmann::ordered_json j;
  j["dist"] = kTableDist[1];
  j["scoring"] = "paper";
  auto rows = nlohmann::ordered_json::array();
  for (const auto& r : f.rows) {
    nlohmann::ordered_json rj{{"kind", r.kind}, {"obstacles", r.obstacles}, {"scenario", r.level ? r.level->scenario : ""}};
    nlohmann::ordered_json mj;
    for (const auto& [m, o] : r.ours) {
      nlohmann::ordered_json e{{"precision", o[1].precision}, {"recall", o[1].recall}, {"pos_err", o[1].pos_err}};
      if (const char* role = fit_role(m); *role) e["role"] = role;
      if (const auto sp = r.spread.find(m); sp != r.spread.end())
        e["seed_recall"] = {{"min", sp->second.first}, {"max", sp->second.second}};
      const auto p = r.paper.find(m);
      if (p != r.paper.end() && p->second[1]) {
        e["paper"] = {{"precision", p->second[1]->precision}, {"recall", p->second[1]->recall},
                      {"pos_err", p->second[1]->pos_err}, {"table", p->second[1]->table}, {"line", p->second[1]->line}};
        e["recall_diff"] = o[1].recall - p->second[1]->recall;
      }
      mj[m] = e;
    }
    rj["methods"] = mj;
    rows.push_back(rj);
  }
  j["rows"] = rows;
  nlohmann::ordered_json merit;
  for (const auto& [m, v] : f.merit) merit[m] = {{"mean_abs_recall_diff", v.first}, {"rows", v.second}};
  j["merit"] = merit;
  auto bj = nlohmann::ordered_json::array();
  for (const auto& b : bounds) {
    const BoundsCheck c = check_bounds(f, b);
    if (!c.rows) continue;
    nlohmann::ordered_json e{{"method", b.method}, {"kind", b.kind.empty() ? "all" : b.kind}, {"row", b.row},
                             {"mean", b.mean}};
    e[b.precision_within >= 0 ? "precision_within" : "precision"] =
        b.precision_within >= 0 ? b.precision_within : b.precision;
    e.update({{"precision_required", b.precision_required}, {"gate", b.gate}, {"rows", c.rows}, {"mean_abs_recall_diff", c.mean},
              {"rows_ok", c.rows_ok}, {"mean_ok", c.mean_ok}, {"precision_ok", c.precision_ok}, {"pass", c.pass()}});
    bj.push_back(e);
  }
  j["bounds"] = bj;
  j["pass"] = bounds_pass(f, bounds);
  return j;
}

}  // namespace storm::reports
