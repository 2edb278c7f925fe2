#include "harness/scoring.hpp"

#include <algorithm>
#include <tuple>

namespace storm::harness {

Counts& Counts::operator+=(const Counts& o) {
  tp += o.tp;
  fp += o.fp;
  fn += o.fn;
  err_sum += o.err_sum;
  return *this;
}

std::vector<Match> match_pairs(const std::vector<Eigen::Vector3d>& truth,
                               const std::vector<Eigen::Vector3d>& dets, double dist) {
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < truth.size(); ++i)
    for (size_t j = 0; j < dets.size(); ++j) {
      const double d = (truth[i] - dets[j]).norm();
      if (d <= dist) pairs.emplace_back(d, i, j);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> t_used(truth.size(), false), d_used(dets.size(), false);
  std::vector<Match> out;
  for (const auto& [d, i, j] : pairs) {
    if (t_used[i] || d_used[j]) continue;
    t_used[i] = d_used[j] = true;
    out.push_back({i, j, d});
  }
  return out;
}

Counts match_frame(const std::vector<Eigen::Vector3d>& truth, const std::vector<Eigen::Vector3d>& dets,
                   double dist) {
  Counts c;
  for (const auto& m : match_pairs(truth, dets, dist)) {
    ++c.tp;
    c.err_sum += m.distance;
  }
  c.fn = truth.size() - c.tp;
  c.fp = dets.size() - c.tp;
  return c;
}

Metrics metrics(const Counts& c) {
  Metrics m;
  m.tp = c.tp;
  m.fp = c.fp;
  m.fn = c.fn;
  if (c.tp + c.fp) m.precision = static_cast<double>(c.tp) / static_cast<double>(c.tp + c.fp);
  if (c.tp + c.fn) m.recall = static_cast<double>(c.tp) / static_cast<double>(c.tp + c.fn);
  if (m.precision + m.recall > 0) m.f1 = 2 * m.precision * m.recall / (m.precision + m.recall);
  if (c.tp) m.pos_err = c.err_sum / static_cast<double>(c.tp);
  return m;
}

}  // namespace storm::harness
