#include "harness/scoring.hpp"

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace storm::harness {

Counts& Counts::operator+=(const Counts& o) {
  tp += o.tp;
  fp += o.fp;
  fn += o.fn;
  err_sum += o.err_sum;
  hits += o.hits;
  ignored += o.ignored;
  return *this;
}

Scoring parse_scoring(const std::string& s) {
  if (s == "paper") return Scoring::paper;
  if (s == "strict") return Scoring::strict;
  throw std::invalid_argument("scoring '" + s + "': allowed paper, strict");
}
const char* scoring_name(Scoring s) { return s == Scoring::paper ? "paper" : "strict"; }

int belongs_to(const Eigen::Vector3d& p, const std::vector<ActorExtent>& actors) {
  int best = -1;
  double best_d = kBelongRadius;
  for (size_t i = 0; i < actors.size(); ++i) {
    const double d = (p - actors[i].marker).head<2>().norm();
    if (d <= best_d) best_d = d, best = static_cast<int>(i);
  }
  if (best >= 0) return best;
  for (size_t i = 0; i < actors.size(); ++i) {
    const auto& a = actors[i];
    if (p.x() >= a.box_min.x() - kBelongMargin && p.x() <= a.box_max.x() + kBelongMargin &&
        p.y() >= a.box_min.y() - kBelongMargin && p.y() <= a.box_max.y() + kBelongMargin)
      return static_cast<int>(i);
  }
  return -1;
}

std::vector<Match> match_pairs(const std::vector<Eigen::Vector3d>& truth,
                               const std::vector<Eigen::Vector3d>& dets, double dist, bool planar) {
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < truth.size(); ++i)
    for (size_t j = 0; j < dets.size(); ++j) {
      const double d = planar ? (truth[i] - dets[j]).head<2>().norm() : (truth[i] - dets[j]).norm();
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
  c.hits = c.tp;
  return c;
}

Metrics metrics(const Counts& c) {
  Metrics m;
  m.tp = c.tp;
  m.fp = c.fp;
  m.fn = c.fn;
  m.hits = c.hits;
  m.ignored = c.ignored;
  if (c.hits + c.fp) m.precision = static_cast<double>(c.hits) / static_cast<double>(c.hits + c.fp);
  if (c.tp + c.fn) m.recall = static_cast<double>(c.tp) / static_cast<double>(c.tp + c.fn);
  if (m.precision + m.recall > 0) m.f1 = 2 * m.precision * m.recall / (m.precision + m.recall);
  if (c.tp) m.pos_err = c.err_sum / static_cast<double>(c.tp);
  return m;
}

}  // namespace storm::harness
