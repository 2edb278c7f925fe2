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
  return "The worlds were calibrated on Dynablox alone (scenarios/README.md): every other method's rows, "
         "lvdot-nc and lvdot (the original LV-DOT's code) among them, are predictions, not fits.";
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
  for (const auto& r : f.rows) {
    const auto p = r.paper.find(b.method);
    if (p == r.paper.end() || !p->second[1]) continue;
    ++c.rows;
    const Metrics& m = r.ours.at(b.method)[1];
    c.rows_ok = c.rows_ok && std::abs(m.recall - p->second[1]->recall) <= b.row + 1e-9;
    c.precision_ok = c.precision_ok && m.precision >= b.precision - 1e-9;
  }
  const auto it = f.merit.find(b.method);
  c.mean_ok = it != f.merit.end() && it->second.first <= b.mean + 1e-9;
  return c;
}

namespace {

std::string row_label(const FidelityRow& r) { return fmt::format("{}, {} obstacles", kind_label(r.kind), r.obstacles); }

std::string verdict(const Fidelity& f, const FidelityBounds& b) {
  const BoundsCheck c = check_bounds(f, b);
  if (!c.rows) return fmt::format("Bounds: {} has no paper row to compare with.", b.method);
  const auto m = f.merit.at(b.method);
  return fmt::format(
      "Bounds ({} against the paper's {}, {} rows): every row within +-{:.2f} of its recall at 0.5 m: {}; mean "
      "|difference| {:.3f} <= {:.2f}: {}; precision >= {:.2f} on every row: {}.",
      b.method, paper_method(b.method), c.rows, b.row, c.rows_ok ? "yes" : "NO", m.first, b.mean,
      c.mean_ok ? "yes" : "NO", b.precision, c.precision_ok ? "yes" : "NO");
}

}  // namespace

void print_fidelity(std::FILE* out, const Fidelity& f, const FidelityBounds& b) {
  fmt::print(out, "Fidelity: recall at DistThresh 0.5 m (the paper's scoring) beside the paper's Tables I and II\n{}\n\n",
             calibration_note());
  fmt::print(out, "{:<26}", "row");
  std::vector<std::string> shown;
  for (const auto& m : f.methods) {
    shown.push_back(m);
    const bool has_paper = f.merit.count(m) > 0;
    fmt::print(out, " | {:>{}}", m, has_paper ? 22 : 6);
  }
  fmt::print(out, "\n{:<26}", "");
  for (const auto& m : shown) {
    if (f.merit.count(m))
      fmt::print(out, " | {:>6} {:>6} {:>7}", "ours", "paper", "diff");
    else
      fmt::print(out, " | {:>{}}", "ours", std::max<size_t>(6, m.size()));
  }
  fmt::print(out, "\n");
  for (const auto& r : f.rows) {
    fmt::print(out, "{:<26}", row_label(r));
    for (const auto& m : shown) {
      const bool merit = f.merit.count(m) > 0;
      const auto o = r.ours.find(m);
      const std::string ours = o == r.ours.end() ? "-" : fmt::format("{:.2f}", o->second[1].recall);
      if (!merit) {
        fmt::print(out, " | {:>{}}", ours, std::max<size_t>(6, m.size()));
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
  for (const auto& m : shown) {
    const auto it = f.merit.find(m);
    if (it == f.merit.end())
      fmt::print(out, " | {:>{}}", "", std::max<size_t>(6, m.size()));
    else
      fmt::print(out, " | {:>14} {:>7}", fmt::format("({})", it->second.second), fmt::format("{:.3f}", it->second.first));
  }
  fmt::print(out, "\n\n{}\n", verdict(f, b));
}

std::string fidelity_markdown(const Fidelity& f, const FidelityBounds& b) {
  std::string s;
  s += "Recall at DistThresh 0.5 m (the paper's scoring) beside the paper's Tables I and II "
       "(`reports/paper_tables.csv`); diff = ours - paper. " + std::string(calibration_note()) + "\n\n| row |";
  std::string rule = "|---|";
  for (const auto& m : f.methods) {
    if (f.merit.count(m)) {
      s += fmt::format(" {} | paper | diff |", m);
      rule += "---|---|---|";
    } else {
      s += fmt::format(" {} |", m);
      rule += "---|";
    }
  }
  s += "\n" + rule + "\n";
  for (const auto& r : f.rows) {
    s += "| " + row_label(r) + " |";
    for (const auto& m : f.methods) {
      const auto o = r.ours.find(m);
      const std::string ours = o == r.ours.end() ? "-" : fmt::format("{:.2f}", o->second[1].recall);
      if (!f.merit.count(m)) {
        s += " " + ours + " |";
        continue;
      }
      const auto p = r.paper.find(m);
      if (p == r.paper.end() || !p->second[1] || o == r.ours.end())
        s += fmt::format(" {} | - | |", ours);
      else
        s += fmt::format(" {} | {:.2f} | {:+.2f} |", ours, p->second[1]->recall,
                         o->second[1].recall - p->second[1]->recall);
    }
    s += "\n";
  }
  s += "| **mean \\|diff\\|** |";
  for (const auto& m : f.methods) {
    const auto it = f.merit.find(m);
    s += it == f.merit.end() ? " |" : fmt::format(" | | **{:.3f}** ({} rows) |", it->second.first, it->second.second);
  }
  s += "\n\n" + verdict(f, b) + "\n\n";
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

nlohmann::ordered_json fidelity_json(const Fidelity& f, const FidelityBounds& b) {
  nlohmann::ordered_json j;
  j["dist"] = kTableDist[1];
  j["scoring"] = "paper";
  auto rows = nlohmann::ordered_json::array();
  for (const auto& r : f.rows) {
    nlohmann::ordered_json rj{{"kind", r.kind}, {"obstacles", r.obstacles}, {"scenario", r.level ? r.level->scenario : ""}};
    nlohmann::ordered_json mj;
    for (const auto& [m, o] : r.ours) {
      nlohmann::ordered_json e{{"precision", o[1].precision}, {"recall", o[1].recall}, {"pos_err", o[1].pos_err}};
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
  const BoundsCheck c = check_bounds(f, b);
  j["bounds"] = {{"method", b.method}, {"row", b.row}, {"mean", b.mean}, {"precision", b.precision},
                 {"rows", c.rows}, {"rows_ok", c.rows_ok}, {"mean_ok", c.mean_ok}, {"precision_ok", c.precision_ok},
                 {"pass", c.pass()}};
  return j;
}

}  // namespace storm::reports
