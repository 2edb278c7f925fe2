// GridNet in LibTorch: the only file of the project that includes torch (it compiles slowly).
#include "models/gridnet.hpp"

#include <torch/torch.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/atomic_file.hpp"
#include "models/gridnet_net.hpp"
#include "models/model_file.hpp"

namespace storm::models {

namespace nn = torch::nn;
using torch::Tensor;


std::string torch_config() { return at::show_config(); }

namespace {

Tensor from(const std::vector<float>& v, at::IntArrayRef shape) {
  return torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat32).clone();
}
Tensor from(const std::vector<int64_t>& v, at::IntArrayRef shape) {
  return torch::from_blob(const_cast<int64_t*>(v.data()), shape, torch::kInt64).clone();
}

}  // namespace

Batch make_batch(const BevConfig& c, const std::vector<std::vector<Pillars>>& samples,
                 const std::vector<std::vector<Eigen::Vector3d>>& velocities) {
  Batch b;
  b.batch = static_cast<int>(samples.size());
  b.history = samples.empty() ? 0 : static_cast<int>(samples.front().size());
  b.max_points = c.max_points;
  for (const auto& s : samples)
    for (const auto& p : s) b.pillars = std::max(b.pillars, p.pillars);
  b.pillars = std::max(b.pillars, 1);
  const size_t P = static_cast<size_t>(b.pillars), N = static_cast<size_t>(c.max_points);
  const size_t n = static_cast<size_t>(b.batch) * static_cast<size_t>(b.history);
  b.features.assign(n * kPointFeatures * N * P, 0.f);
  b.mask.assign(n * N * P, 0.f);
  b.cells.assign(n * P, static_cast<int64_t>(c.cells) * c.cells);
  b.velocity.assign(n * 3, 0.f);
  const size_t g2 = static_cast<size_t>(c.cells) * static_cast<size_t>(c.cells);
  if (c.free_space == 1) b.free.assign(n * g2, 0.f);
  size_t s_i = 0;
  for (size_t i = 0; i < samples.size(); ++i)
    for (size_t t = 0; t < samples[i].size(); ++t, ++s_i) {
      const Pillars& p = samples[i][t];
      const size_t Ps = static_cast<size_t>(p.pillars);
      for (size_t row = 0; row < kPointFeatures * N; ++row)
        std::copy_n(p.features.data() + row * Ps, Ps,
                    b.features.data() + (s_i * kPointFeatures * N + row) * P);
      for (size_t row = 0; row < N; ++row)
        std::copy_n(p.mask.data() + row * Ps, Ps, b.mask.data() + (s_i * N + row) * P);
      std::copy(p.cells.begin(), p.cells.end(), b.cells.begin() + static_cast<std::ptrdiff_t>(s_i * P));
      for (int k = 0; k < 3; ++k)
        b.velocity[s_i * 3 + static_cast<size_t>(k)] = static_cast<float>(velocities[i][t][k]);
      if (c.free_space != 1) continue;
      if (p.free.size() != g2)
        throw std::invalid_argument(
            fmt::format("gridnet: a scan of {} free-space cells, the grid has {}", p.free.size(), g2));
      std::copy(p.free.begin(), p.free.end(), b.free.begin() + static_cast<std::ptrdiff_t>(s_i * g2));
    }
  return b;
}

struct GridNet::Impl {
  GridNetConfig cfg;
  std::shared_ptr<net::Base> net;
  std::unique_ptr<torch::optim::Adam> adam;
  std::string card;
  Tensor radius_mask;
  // inference cache
  std::deque<ScanInput> raw;
  std::deque<net::Enc> enc;
  std::deque<Eigen::Vector2d> enc_center;  // each kept encoding's grid (aligned: redone when used elsewhere)
  // each kept scan's ray crossings over its grid and kFreeMargin cells around (free space only):
  // re-encoding it in a moved grid windows them instead of walking its rays again
  std::deque<FreeSpaceCounts> free;
  int last_encoded = 0;  // encoder passes of the last infer
  bool last_recurred = false;  // the last infer ran the older scans' LSTM steps itself
  static constexpr int kFreeMargin = 24;  // 4.8 m: the history's 0.6 s at 8 m/s
  // Each kept scan's number (scans since the cache was reset), and the LSTM over the next answer's
  // T - 1 older scans, run by prepare between scans: valid for the answer whose oldest scan is
  // `first` in the grid centred on `center` (then its encodings are the ones it was run on).
  std::deque<uint64_t> seq;
  uint64_t next_seq = 0;
  struct Prefix {
    bool valid = false;
    uint64_t first = 0;
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    net::LstmState state;
  } prefix;
  // The LSTM over the kept scans at `slots` (their encodings as they are now).
  net::LstmState recur(const std::vector<size_t>& slots) {
    std::vector<const net::Enc*> older;
    std::vector<Tensor> v;
    for (const size_t t : slots) {
      older.push_back(&enc[t]);
      v.push_back(velocity(raw[t]));
    }
    return net->recur(older, v);
  }
  static Tensor velocity(const ScanInput& s) {
    const std::vector<float> v{static_cast<float>(s.v_body.x()), static_cast<float>(s.v_body.y()),
                               static_cast<float>(s.v_body.z())};
    return from(v, {1, 3});
  }

  // One scan encoded in the grid centred on `at`, its free space windowed from `counts` where
  // they cover that grid (empty counts: walked anew).
  net::Enc encode(const ScanInput& s, const Eigen::Vector2d& at, const FreeSpaceCounts& counts) const {
    const Pillars p = pillarize(cfg.bev, s, at, &counts);
    const Batch b = make_batch(cfg.bev, {{p}}, {{s.v_body}});
    const auto in = inputs(b);
    return net->encode(in.feats, in.mask, in.cells, in.free);
  }

  explicit Impl(const GridNetConfig& c) : cfg(c), net(net::make(c)) {
    const auto m = models::radius_mask(c.bev);
    std::vector<float> mf(m.begin(), m.end());
    radius_mask = from(mf, {static_cast<int64_t>(mf.size())});
  }
  struct In {
    Tensor feats, mask, cells, vel, free;
  };
  In inputs(const Batch& b) const {
    const int64_t n = static_cast<int64_t>(b.batch) * b.history, g = cfg.bev.cells;
    if ((cfg.bev.free_space == 1) != !b.free.empty() ||
        (!b.free.empty() && b.free.size() != static_cast<size_t>(n * g * g)))
      throw std::invalid_argument(
          fmt::format("gridnet: a batch with {} free-space values, the model takes {}", b.free.size(),
                      cfg.bev.free_space == 1 ? n * g * g : 0));
    return {from(b.features, {n, kPointFeatures, b.max_points, b.pillars}),
            from(b.mask, {n, 1, b.max_points, b.pillars}), from(b.cells, {n, b.pillars}),
            from(b.velocity, {static_cast<int64_t>(b.batch), b.history, 3}),
            b.free.empty() ? Tensor() : from(b.free, {n, 1, g, g})};
  }
  Tensor logits(const Batch& b) {
    if (b.history != cfg.history)
      throw std::invalid_argument(
          fmt::format("gridnet: a batch of {} scans per sample, the model takes {}", b.history, cfg.history));
    const In in = inputs(b);
    return net->decode(net->encode(in.feats, in.mask, in.cells, in.free), in.vel, b.batch);
  }
  std::pair<Tensor, TrainStats> loss(const Batch& b) {
    const Tensor z = logits(b);
    const Tensor y =
        from(b.target, {static_cast<int64_t>(b.batch), static_cast<int64_t>(cfg.bev.cells) * cfg.bev.cells});
    const Tensor m = radius_mask.unsqueeze(0).expand_as(z);
    const Tensor pw = torch::full({1}, kPosWeight);
    Tensor bce_map = torch::binary_cross_entropy_with_logits(z, y, {}, pw, at::Reduction::None);
    if (!b.weight.empty()) {
      if (b.weight.size() != b.target.size())
        throw std::invalid_argument(fmt::format("gridnet: {} cell weights for {} target cells", b.weight.size(),
                                                b.target.size()));
      bce_map = bce_map * from(b.weight, {z.size(0), z.size(1)});
    }
    const Tensor bce = (bce_map * m).sum() / m.sum();
    const Tensor p = torch::sigmoid(z) * m;
    const Tensor inter = (p * y).sum(1), denom = p.sum(1) + (y * m).sum(1);
    const Tensor dice = ((2 * inter + 1.0) / (denom + 1.0)).mean();
    const Tensor total = 0.7 * bce + 0.3 * (1 - dice);
    return {total, {total.item<double>(), bce.item<double>(), dice.item<double>()}};
  }
  static constexpr double kPosWeight = 5.0;
};

GridNet::GridNet(const GridNetConfig& config, uint64_t seed) {
  config.validate();
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(config);
}
GridNet::GridNet(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GridNet::~GridNet() = default;
GridNet::GridNet(GridNet&&) noexcept = default;
GridNet& GridNet::operator=(GridNet&&) noexcept = default;

const GridNetConfig& GridNet::config() const { return impl_->cfg; }
const std::string& GridNet::card() const { return impl_->card; }
void GridNet::set_floor(double floor) {
  if (!std::isfinite(floor)) throw std::invalid_argument("gridnet: the floor's z is not finite");
  impl_->cfg.bev.floor = floor;
  reset_cache();
}
void GridNet::set_z_min(double z_min) {
  GridNetConfig c = impl_->cfg;
  c.bev.z_min = z_min;
  c.validate();  // the z band among the rest
  impl_->cfg = c;
  reset_cache();
}
int64_t GridNet::parameters() const {
  int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

std::string GridNet::archive(const std::string& card, bool with_optimizer) const {
  torch::serialize::OutputArchive ar;
  impl_->net->save(ar);
  if (with_optimizer && impl_->adam) {  // Adam's moments: a resumed training continues exactly
    torch::serialize::OutputArchive oa;
    impl_->adam->save(oa);
    ar.write("storm_optimizer", oa);
  }
  ar.write("storm_card", c10::IValue(card));
  // Through memory: a zip written to a path names its records after the file, so the same weights
  // would give different bytes under different names.
  std::ostringstream bytes;
  ar.save_to(bytes);
  return bytes.str();
}


void GridNet::save(const std::string& path, const std::string& card, bool with_optimizer) const {
  const std::string data = model_file(config_string(impl_->cfg), archive(card, with_optimizer));
  common::write_file_atomic(path, data);
  impl_->card = card;
}

namespace {
// What LibTorch says about a damaged file, on one line of at most 200 characters. Its reader
// throws c10::Error, and torch::jit::ErrorReport (a std::exception) when the archive's code is
// damaged.
std::string torch_message(const std::exception& e) {
  const auto* c10 = dynamic_cast<const c10::Error*>(&e);
  const std::string all = c10 ? c10->what_without_backtrace() : e.what();
  std::string out;
  for (const char ch : all) {
    if (out.size() >= 200) break;
    const bool space = std::isspace(static_cast<unsigned char>(ch)) != 0;
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : ch;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace

GridNet GridNet::load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw ModelError(
        fmt::format("{}: no such model file (train one with storm train, or use models/gridnet.pt)", path));
  CheckedFile file = checked_file(path);
  const GridNetConfig cfg = parse_config(file.config, path);
  std::istringstream archive(std::move(file.archive));
  torch::serialize::InputArchive ar;
  try {
    ar.load_from(archive);
  } catch (const std::exception& e) {
    throw ModelError(fmt::format("{}: not a GridNet model file (truncated or another format): {}", path, torch_message(e)));
  }
  c10::IValue v;
  auto impl = std::make_unique<Impl>(cfg);
  // Module::load takes each tensor's shape from the file, so the shapes are compared here: weights
  // of another configuration would otherwise fail only inside the first inference.
  std::vector<std::pair<std::string, std::vector<int64_t>>> shapes;
  for (const auto& p : impl->net->named_parameters()) shapes.emplace_back(p.key(), p.value().sizes().vec());
  try {
    impl->net->load(ar);
  } catch (const std::exception& e) {
    throw ModelError(fmt::format("{}: weights do not match the configuration ({}): {}", path,
                                 config_string(cfg), torch_message(e)));
  }
  const auto params = impl->net->named_parameters();
  for (const auto& [name, shape] : shapes) {
    const auto now = params[name].sizes().vec();
    if (now != shape)
      throw ModelError(fmt::format("{}: weights do not match the configuration ({}): {} is [{}] in the file, [{}] "
                                   "for the configuration",
                                   path, config_string(cfg), name, fmt::join(now, ","), fmt::join(shape, ",")));
  }
  if (ar.try_read("storm_card", v) && v.isString()) impl->card = v.toStringRef();
  torch::serialize::InputArchive oa;
  if (ar.try_read("storm_optimizer", oa)) {
    impl->adam =
        std::make_unique<torch::optim::Adam>(impl->net->parameters(), torch::optim::AdamOptions(1e-3));
    try {
      impl->adam->load(oa);
    } catch (const std::exception& e) {
      throw ModelError(fmt::format("{}: the optimizer state does not match the weights: {}", path,
                                   torch_message(e)));
    }
  }
  return GridNet(std::move(impl));
}

std::vector<std::vector<float>> GridNet::predict(const Batch& b) {
  torch::NoGradGuard ng;
  const Tensor p = torch::sigmoid(impl_->logits(b)).contiguous();
  std::vector<std::vector<float>> out(static_cast<size_t>(b.batch));
  const int64_t cells = p.size(1);
  for (int64_t i = 0; i < p.size(0); ++i)
    out[static_cast<size_t>(i)].assign(p[i].data_ptr<float>(), p[i].data_ptr<float>() + cells);
  return out;
}

TrainStats GridNet::loss(const Batch& b) {
  torch::NoGradGuard ng;
  return impl_->loss(b).second;
}

TrainStats GridNet::train_step(const Batch& b, double lr) {
  if (!impl_->adam)
    impl_->adam =
        std::make_unique<torch::optim::Adam>(impl_->net->parameters(), torch::optim::AdamOptions(lr));
  for (auto& g : impl_->adam->param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
  impl_->adam->zero_grad();
  auto [total, stats] = impl_->loss(b);
  total.backward();
  impl_->adam->step();
  return stats;
}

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

double bev_loss(const std::vector<float>& logits, const std::vector<float>& target,
                const std::vector<uint8_t>& mask, double pos_weight, double w_bce, double w_dice) {
  const int64_t n = static_cast<int64_t>(logits.size());
  const Tensor z = from(logits, {1, n}), y = from(target, {1, n});
  std::vector<float> mf(mask.begin(), mask.end());
  const Tensor m = from(mf, {1, n});
  const Tensor bce =
      (torch::binary_cross_entropy_with_logits(z, y, {}, torch::full({1}, pos_weight), at::Reduction::None) *
       m)
          .sum() /
      m.sum();
  const Tensor p = torch::sigmoid(z) * m;
  const Tensor dice = (2 * (p * y).sum() + 1.0) / (p.sum() + (y * m).sum() + 1.0);
  return (w_bce * bce + w_dice * (1 - dice)).item<double>();
}

void set_torch_threads(int threads) { at::set_num_threads(std::max(1, threads)); }

}  // namespace storm::models
