#include "models/bev.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <type_traits>

namespace storm::models {

Eigen::Vector2d grid_center(const BevConfig& c, const Eigen::Vector3d& p) {
  return {std::round(p.x() / c.resolution) * c.resolution, std::round(p.y() / c.resolution) * c.resolution};
}

int64_t cell_of(const BevConfig& c, const Eigen::Vector2d& center, const Eigen::Vector2d& w) {
  const Eigen::Vector2d e = w - center;
  const double col = std::floor((e.x() + c.half()) / c.resolution),
               row = std::floor((e.y() + c.half()) / c.resolution);
  if (!(col >= 0 && row >= 0 && col < c.cells && row < c.cells)) return -1;
  return static_cast<int64_t>(row) * c.cells + static_cast<int64_t>(col);
}

Eigen::Vector2d cell_center(const BevConfig& c, const Eigen::Vector2d& center, int64_t cell) {
  const double row = static_cast<double>(cell / c.cells), col = static_cast<double>(cell % c.cells);
  return center +
         Eigen::Vector2d((col + 0.5) * c.resolution - c.half(), (row + 0.5) * c.resolution - c.half());
}

Pillars pillarize(const BevConfig& c, const ScanInput& scan, const Eigen::Vector2d& center) {
  return pillarize(c, scan, center, nullptr);
}

Pillars pillarize(const BevConfig& c, const ScanInput& scan, const Eigen::Vector2d& center,
                  const FreeSpaceCounts* counts) {
  // Points of each cell, in scan order, at most max_points: one stable counting sort by cell (a
  // map of vectors cost as much as the training step's convolutions; std::stable_sort, the same
  // order, was 0.1 of GridNet's answer).
  struct Q {
    int64_t cell;
    double x, y, z;  // grid frame
    float i;         // intensity
  };
  std::vector<Q> q;
  q.reserve(scan.points.size());
  for (const auto& p : scan.points) {
    const Eigen::Vector3d ps(p[0], p[1], p[2]);
    const double r = ps.norm();
    if (!std::isfinite(r) || r < c.min_range) continue;
    const Eigen::Vector3d w = scan.T_world_sensor * ps;
    const double h = w.z() - c.floor;  // height above the floor
    if (h < c.z_min || h > c.z_max) continue;
    const int64_t cell = cell_of(c, center, w.head<2>());
    if (cell < 0) continue;
    q.push_back({cell, w.x() - center.x(), w.y() - center.y(), h, std::isfinite(p[3]) ? p[3] : 0.f});
  }
  {
    const size_t cells = static_cast<size_t>(c.cells) * static_cast<size_t>(c.cells);
    std::vector<uint32_t> first(cells + 1, 0);
    for (const Q& x : q) ++first[static_cast<size_t>(x.cell) + 1];
    for (size_t k = 0; k < cells; ++k) first[k + 1] += first[k];
    std::vector<Q> sorted(q.size());
    for (const Q& x : q) sorted[first[static_cast<size_t>(x.cell)]++] = x;
    q = std::move(sorted);
  }
  size_t P = 0;
  for (size_t i = 0; i < q.size(); ++i) P += i == 0 || q[i].cell != q[i - 1].cell;
  Pillars out;
  out.pillars = static_cast<int>(P);
  const size_t N = static_cast<size_t>(c.max_points);
  out.features.assign(kPointFeatures * N * P, 0.f);
  out.mask.assign(N * P, 0.f);
  out.cells.reserve(P);
  size_t pi = 0;
  for (size_t a = 0; a < q.size(); ++pi) {
    size_t e = a;
    while (e < q.size() && q[e].cell == q[a].cell) ++e;
    const size_t b = std::min(e, a + N);  // the first max_points in scan order
    const int64_t cell = q[a].cell;
    out.cells.push_back(cell);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (size_t k = a; k < b; ++k) mean += Eigen::Vector3d(q[k].x, q[k].y, q[k].z);
    mean /= static_cast<double>(b - a);
    const Eigen::Vector2d cc = cell_center(c, Eigen::Vector2d::Zero(), cell);
    for (size_t n = 0; n < b - a; ++n) {
      const Eigen::Vector4d v(q[a + n].x, q[a + n].y, q[a + n].z, q[a + n].i);
      const float f[kPointFeatures] = {static_cast<float>(0.1 * v.x()),
                                       static_cast<float>(0.1 * v.y()),
                                       static_cast<float>(0.5 * v.z()),
                                       static_cast<float>(v[3] / 255.0),
                                       static_cast<float>(5.0 * (v.x() - mean.x())),
                                       static_cast<float>(5.0 * (v.y() - mean.y())),
                                       static_cast<float>(5.0 * (v.z() - mean.z())),
                                       static_cast<float>(5.0 * (v.x() - cc.x())),
                                       static_cast<float>(5.0 * (v.y() - cc.y()))};
      for (int k = 0; k < kPointFeatures; ++k) out.features[(static_cast<size_t>(k) * N + n) * P + pi] = f[k];
      out.mask[n * P + pi] = 1.f;
    }
    a = e;
  }
  if (c.free_space == 1 && !(counts && free_space_window(c, *counts, center, out.free)))
    out.free = free_space_grid(c, scan, center);
  return out;
}

namespace {

// The lattice index of a grid's first column (row): its centre is snapped to the lattice, and
// `cells` is even, so the grid's lower edge lies on a lattice line.
int64_t first_cell(const BevConfig& c, double center) {
  return static_cast<int64_t>(std::llround(center / c.resolution)) - c.cells / 2;
}

}  // namespace

FreeSpaceCounts free_space_counts(const BevConfig& c, const ScanInput& scan, const Eigen::Vector2d& center,
                                  int margin) {
  FreeSpaceCounts f;
  f.col0 = first_cell(c, center.x()) - margin;
  f.row0 = first_cell(c, center.y()) - margin;
  f.cols = f.rows = c.cells + 2 * margin;
  f.n.assign(static_cast<size_t>(f.cols) * static_cast<size_t>(f.rows), 0.f);
  const Eigen::Vector3d o = scan.T_world_sensor.translation();
  // Lattice coordinates (cells, continuous) of the sensor; each ray is walked cell by cell from the
  // sensor's cell to the return's (Amanatides and Woo), the return's own cell not counted. Nothing
  // here depends on the window but which cells are kept.
  const double ou = o.x() / c.resolution, ov = o.y() / c.resolution;
  const int64_t u0 = static_cast<int64_t>(std::floor(ou)), v0 = static_cast<int64_t>(std::floor(ov));
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (const auto& p : scan.points) {
    const Eigen::Vector3d ps(p[0], p[1], p[2]);
    const double r = ps.norm();
    if (!std::isfinite(r) || r < c.min_range) continue;
    const Eigen::Vector3d w = scan.T_world_sensor * ps;
    const double du = (w.x() - o.x()) / c.resolution, dv = (w.y() - o.y()) / c.resolution, dz = w.z() - o.z();
    const int su = du > 0 ? 1 : -1, sv = dv > 0 ? 1 : -1;
    const double tdu = du != 0 ? std::abs(1.0 / du) : inf, tdv = dv != 0 ? std::abs(1.0 / dv) : inf;
    double tu = du != 0 ? (su > 0 ? static_cast<double>(u0 + 1) - ou : ou - static_cast<double>(u0)) * tdu : inf;
    double tv = dv != 0 ? (sv > 0 ? static_cast<double>(v0 + 1) - ov : ov - static_cast<double>(v0)) * tdv : inf;
    int64_t cu = u0 - f.col0, cv = v0 - f.row0;  // window coordinates
    const int64_t eu = static_cast<int64_t>(std::floor(ou + du)) - f.col0,
                  ev = static_cast<int64_t>(std::floor(ov + dv)) - f.row0;
    const int64_t steps = std::abs(eu - cu) + std::abs(ev - cv);
    const double z_sensor = o.z() - c.floor;
    // The walk moves monotonically from the sensor's cell to the return's: when both lie in the
    // window, every cell does, and no step needs the bounds (the usual case: the window is the grid
    // and 24 cells around). The step itself is chosen without a branch: which axis comes next is a
    // coin toss to the branch predictor, and the ray walk was a tenth of GridNet's time.
    const bool inside = std::min(cu, eu) >= 0 && std::min(cv, ev) >= 0 && std::max(cu, eu) < f.cols &&
                        std::max(cv, ev) < f.rows;
    // One walk, with or without the bounds: the compiler drops the checks from the second.
    const auto walk = [&](auto checked) {
      float* n = f.n.data();
      int64_t at = cv * f.cols + cu;
      const int64_t step_u = su, step_v = sv * static_cast<int64_t>(f.cols);
      double t0 = 0;
      for (int64_t s = 0; s < steps; ++s) {
        const double t1 = std::min(tu, tv);
        const double z = z_sensor + 0.5 * (t0 + t1) * dz;
        const bool in_band = z >= kFreeZLow && z <= kFreeZHigh;
        const bool along_u = tu < tv;
        if constexpr (decltype(checked)::value) {
          if (in_band && cu >= 0 && cv >= 0 && cu < f.cols && cv < f.rows) n[at] += 1.f;
          cu += along_u ? su : 0;
          cv += along_u ? 0 : sv;
        } else {
          n[at] += in_band ? 1.f : 0.f;
        }
        at += along_u ? step_u : step_v;
        tu = along_u ? tu + tdu : tu;
        tv = along_u ? tv : tv + tdv;
        t0 = t1;
      }
    };
    if (inside) walk(std::false_type{});
    else walk(std::true_type{});
  }
  return f;
}

bool free_space_window(const BevConfig& c, const FreeSpaceCounts& f, const Eigen::Vector2d& center,
                       std::vector<float>& out) {
  const int64_t dc = first_cell(c, center.x()) - f.col0, dr = first_cell(c, center.y()) - f.row0;
  if (dc < 0 || dr < 0 || dc + c.cells > f.cols || dr + c.cells > f.rows) return false;
  const size_t g = static_cast<size_t>(c.cells);
  out.resize(g * g);
  for (size_t row = 0; row < g; ++row) {
    const float* src = f.n.data() + (static_cast<size_t>(dr) + row) * static_cast<size_t>(f.cols) +
                       static_cast<size_t>(dc);
    for (size_t col = 0; col < g; ++col) out[row * g + col] = 1.f - std::exp(-0.5f * src[col]);
  }
  return true;
}

std::vector<float> free_space_grid(const BevConfig& c, const ScanInput& scan, const Eigen::Vector2d& center) {
  std::vector<float> out;
  free_space_window(c, free_space_counts(c, scan, center, 0), center, out);
  return out;
}

std::vector<uint8_t> target_grid(const BevConfig& c, const Eigen::Vector2d& center,
                                 const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& boxes) {
  std::vector<uint8_t> g(static_cast<size_t>(c.cells) * static_cast<size_t>(c.cells), 0);
  for (const auto& [lo, hi] : boxes) {
    const int64_t mid = cell_of(c, center, 0.5 * (lo + hi).head<2>());
    if (mid >= 0) g[static_cast<size_t>(mid)] = 1;
    const Eigen::Vector2d e0 = lo.head<2>() - center, e1 = hi.head<2>() - center;
    const int c0 = static_cast<int>(std::floor((e0.x() + c.half()) / c.resolution)),
              c1 = static_cast<int>(std::floor((e1.x() + c.half()) / c.resolution)),
              r0 = static_cast<int>(std::floor((e0.y() + c.half()) / c.resolution)),
              r1 = static_cast<int>(std::floor((e1.y() + c.half()) / c.resolution));
    for (int r = std::max(0, r0); r <= std::min(c.cells - 1, r1); ++r)
      for (int col = std::max(0, c0); col <= std::min(c.cells - 1, c1); ++col) {
        const int64_t cell = static_cast<int64_t>(r) * c.cells + col;
        const Eigen::Vector2d cc = cell_center(c, center, cell);
        if (cc.x() >= lo.x() && cc.x() <= hi.x() && cc.y() >= lo.y() && cc.y() <= hi.y())
          g[static_cast<size_t>(cell)] = 1;
      }
  }
  return g;
}

std::vector<uint8_t> visible_target_grid(const BevConfig& c, const Eigen::Vector2d& center,
                                         const Eigen::Vector3d& sensor_position,
                                         const std::vector<Eigen::Vector3d>& returns) {
  std::vector<uint8_t> g(static_cast<size_t>(c.cells) * static_cast<size_t>(c.cells), 0);
  for (const auto& p : returns) {
    const double h = p.z() - c.floor;
    if (h < c.z_min || h > c.z_max || (p - sensor_position).norm() < c.min_range) continue;
    const int64_t cell = cell_of(c, center, p.head<2>());
    if (cell >= 0) g[static_cast<size_t>(cell)] = 1;
  }
  return g;
}

std::vector<uint8_t> radius_mask(const BevConfig& c) {
  std::vector<uint8_t> m(static_cast<size_t>(c.cells) * static_cast<size_t>(c.cells), 0);
  for (int64_t cell = 0; cell < static_cast<int64_t>(m.size()); ++cell)
    m[static_cast<size_t>(cell)] = cell_center(c, Eigen::Vector2d::Zero(), cell).norm() <= c.radius;
  return m;
}

std::vector<Eigen::Vector2d> dynamic_cells_to_detections(const BevConfig& c, const Eigen::Vector2d& center,
                                                         const std::vector<float>& prob, float threshold,
                                                         int min_cells, std::vector<int>* component) {
  const int n = c.cells;
  std::vector<int> label(prob.size(), -1);  // the component a cell joined (its first cell's index)
  std::vector<int> index_of(component ? prob.size() : 0, -1);  // first cell -> detection index
  std::vector<Eigen::Vector2d> out;
  std::vector<int64_t> stack;
  for (int64_t s = 0; s < static_cast<int64_t>(prob.size()); ++s) {
    if (prob[static_cast<size_t>(s)] < threshold || label[static_cast<size_t>(s)] >= 0) continue;
    const int id = static_cast<int>(s);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double w = 0;
    int count = 0;
    stack.assign(1, s);
    label[static_cast<size_t>(s)] = id;
    while (!stack.empty()) {
      const int64_t q = stack.back();
      stack.pop_back();
      const double p = prob[static_cast<size_t>(q)];
      sum += p * cell_center(c, center, q);
      w += p;
      ++count;
      const int r = static_cast<int>(q / n), col = static_cast<int>(q % n);
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = r + dr, cc = col + dc;
          if (rr < 0 || cc < 0 || rr >= n || cc >= n) continue;
          const int64_t t = static_cast<int64_t>(rr) * n + cc;
          if (prob[static_cast<size_t>(t)] >= threshold && label[static_cast<size_t>(t)] < 0) {
            label[static_cast<size_t>(t)] = id;
            stack.push_back(t);
          }
        }
    }
    if (count >= min_cells) {
      out.push_back(sum / w);
      if (component) index_of[static_cast<size_t>(s)] = static_cast<int>(out.size() - 1);
    }
  }
  if (component) {
    component->assign(prob.size(), -1);
    for (size_t q = 0; q < prob.size(); ++q)
      if (label[q] >= 0) (*component)[q] = index_of[static_cast<size_t>(label[q])];
  }
  return out;
}

std::vector<float> small_mover_weights(const BevConfig& c, const std::vector<uint8_t>& target, int full_cells,
                                       double max_weight) {
  std::vector<float> w(target.size(), 1.f);
  if (full_cells <= 1 || max_weight <= 1) return w;
  const std::vector<float> prob(target.begin(), target.end());
  std::vector<int> component;
  dynamic_cells_to_detections(c, Eigen::Vector2d::Zero(), prob, 0.5f, 1, &component);
  std::vector<int> size;
  for (const int k : component)
    if (k >= 0) {
      if (static_cast<size_t>(k) >= size.size()) size.resize(static_cast<size_t>(k) + 1, 0);
      ++size[static_cast<size_t>(k)];
    }
  for (size_t q = 0; q < w.size(); ++q)
    if (component[q] >= 0)
      w[q] = static_cast<float>(
          std::clamp(static_cast<double>(full_cells) / size[static_cast<size_t>(component[q])], 1.0, max_weight));
  return w;
}

std::vector<Eigen::Vector2d> split_at_peaks(const BevConfig& c, const Eigen::Vector2d& center,
                                            const std::vector<float>& prob, double radius,
                                            std::vector<int>& component) {
  std::vector<int64_t> cells;
  for (size_t k = 0; k < component.size(); ++k)
    if (component[k] >= 0) cells.push_back(static_cast<int64_t>(k));
  std::stable_sort(cells.begin(), cells.end(), [&](int64_t a, int64_t b) {
    return prob[static_cast<size_t>(a)] > prob[static_cast<size_t>(b)];
  });
  struct Peak {
    int blob;
    Eigen::Vector2d at;
  };
  std::vector<Peak> peaks;
  auto nearest = [&](int blob, const Eigen::Vector2d& p, double within) {
    int best = -1;
    double best_d = within;
    for (size_t i = 0; i < peaks.size(); ++i) {
      const double d = (peaks[i].at - p).norm();
      if (peaks[i].blob == blob && d < best_d) best_d = d, best = static_cast<int>(i);
    }
    return best;
  };
  for (const int64_t k : cells) {
    const Eigen::Vector2d p = cell_center(c, center, k);
    const int blob = component[static_cast<size_t>(k)];
    if (nearest(blob, p, radius) < 0) peaks.push_back({blob, p});
  }
  std::vector<Eigen::Vector2d> sum(peaks.size(), Eigen::Vector2d::Zero());
  std::vector<double> weight(peaks.size(), 0.0);
  for (const int64_t k : cells) {
    const Eigen::Vector2d p = cell_center(c, center, k);
    const int i = nearest(component[static_cast<size_t>(k)], p, std::numeric_limits<double>::infinity());
    component[static_cast<size_t>(k)] = i;
    sum[static_cast<size_t>(i)] += prob[static_cast<size_t>(k)] * p;
    weight[static_cast<size_t>(i)] += prob[static_cast<size_t>(k)];
  }
  std::vector<Eigen::Vector2d> out(peaks.size());
  for (size_t i = 0; i < peaks.size(); ++i) out[i] = sum[i] / weight[i];
  return out;
}

}  // namespace storm::models
