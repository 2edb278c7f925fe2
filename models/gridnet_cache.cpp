// GridNet's inference cache (gridnet.hpp, GridNet::infer and GridNet::prepare): the kept scans'
// encodings, re-encoded only when the grid moves a cell, and the LSTM over the older scans run
// between scans.
#include <vector>

#include "models/gridnet_impl.hpp"

namespace storm::models {

void GridNet::reset_cache() {
  impl_->raw.clear();
  impl_->enc.clear();
  impl_->enc_center.clear();
  impl_->free.clear();
  impl_->seq.clear();
  impl_->next_seq = 0;
  impl_->prefix.valid = false;
}

int GridNet::last_encoded() const { return impl_->last_encoded; }
bool GridNet::last_recurred() const { return impl_->last_recurred; }

int GridNet::prepare() {
  torch::NoGradGuard ng;
  Impl& m = *impl_;
  const auto& c = m.cfg.bev;
  const size_t span = static_cast<size_t>((m.cfg.history - 1) * m.cfg.stride + 1);
  if (m.cfg.aligned != 1 || m.raw.size() < 2 || m.raw.size() + 1 < span) return 0;
  const Eigen::Vector3d p = m.raw.back().T_world_sensor.translation(),
                        q = m.raw[m.raw.size() - 2].T_world_sensor.translation();
  const Eigen::Vector2d next = grid_center(c, 2 * p - q);
  // The next infer drops the oldest scan once the history is full: the scans it will use are the
  // kept ones at 1, 1 + stride, ... (0, stride, ... while the history fills).
  const size_t first = m.raw.size() == span ? 1 : 0;
  int encoded = 0;
  std::vector<size_t> slots;  // the next answer's T - 1 older scans
  for (size_t t = first; t < m.raw.size(); t += static_cast<size_t>(m.cfg.stride)) {
    slots.push_back(t);
    if (m.enc_center[t] == next) continue;
    m.enc[t] = m.encode(m.raw[t], next, m.free[t]);
    m.enc_center[t] = next;
    ++encoded;
  }
  if (m.net->steps()) m.prefix = {true, m.seq[first], next, m.recur(slots)};
  return encoded;
}

std::vector<float> GridNet::infer(const ScanInput& scan, Eigen::Vector2d& center) {
  torch::NoGradGuard ng;
  Impl& m = *impl_;
  const auto& c = m.cfg.bev;
  center = grid_center(c, scan.T_world_sensor.translation());
  const bool aligned = m.cfg.aligned == 1;
  auto encode_one = [&](const ScanInput& s, const FreeSpaceCounts& counts) {
    return m.encode(s, aligned ? center : grid_center(c, s.T_world_sensor.translation()), counts);
  };

  m.last_encoded = 1;
  m.last_recurred = false;
  m.raw.push_back(scan);
  m.free.push_back(c.free_space == 1 && aligned ? free_space_counts(c, scan, center, Impl::kFreeMargin)
                                                : FreeSpaceCounts{});
  m.enc.push_back(encode_one(scan, m.free.back()));
  m.enc_center.push_back(center);
  m.seq.push_back(m.next_seq++);
  const size_t span = static_cast<size_t>((m.cfg.history - 1) * m.cfg.stride + 1);  // scans kept
  while (m.raw.size() > span)
    m.raw.pop_front(), m.enc.pop_front(), m.enc_center.pop_front(), m.free.pop_front(), m.seq.pop_front();
  if (m.raw.size() < span) return {};
  for (size_t t = 0; t < m.enc.size(); t += static_cast<size_t>(m.cfg.stride)) {
    // The grid moved a cell since this scan was encoded: re-encoded in the current one, only the T
    // scans used (with a stride, the kept scans in between wait until they are used).
    if (aligned && !(m.enc_center[t] == center)) {
      m.enc[t] = encode_one(m.raw[t], m.free[t]);
      ++m.last_encoded;
      m.enc_center[t] = center;
    }
  }
  Tensor logits;
  if (m.net->steps()) {
    // The LSTM over the older scans, as prepare ran it between scans when it foresaw this grid
    // (the same calls on the same encodings: the same bytes), else now.
    if (!(m.prefix.valid && m.prefix.first == m.seq.front() && m.prefix.center == center)) {
      std::vector<size_t> slots;
      for (size_t t = 0; t + 1 < m.enc.size(); t += static_cast<size_t>(m.cfg.stride)) slots.push_back(t);
      m.prefix = {true, m.seq.front(), center, m.recur(slots)};
      m.last_recurred = true;
    }
    logits = m.net->finish(m.prefix.state, m.enc.back(), Impl::velocity(m.raw.back()));
    m.prefix.valid = false;
  } else {
    net::Enc e;
    std::vector<Tensor> cv, a, b2, z;
    std::vector<float> vel;
    for (size_t t = 0; t < m.enc.size(); t += static_cast<size_t>(m.cfg.stride)) {
      cv.push_back(m.enc[t].canvas);
      a.push_back(m.enc[t].a);
      b2.push_back(m.enc[t].b);
      z.push_back(m.enc[t].z);
      for (int k = 0; k < 3; ++k) vel.push_back(static_cast<float>(m.raw[t].v_body[k]));
    }
    e.canvas = torch::cat(cv, 0);
    e.a = torch::cat(a, 0);
    e.b = torch::cat(b2, 0);
    e.z = torch::cat(z, 0);
    logits = m.net->decode(e, from(vel, {1, m.cfg.history, 3}), 1);
  }
  const Tensor p = torch::sigmoid(logits).contiguous();
  return std::vector<float>(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
}

}  // namespace storm::models
