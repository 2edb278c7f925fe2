// GridNet in LibTorch: construction, the model file, batches, training and the loss (the
// inference cache: gridnet_cache.cpp). LibTorch headers compile slowly: few files include them.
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
#include "models/gridnet_impl.hpp"
#include "models/gridnet_net.hpp"
#include "models/model_file.hpp"

namespace storm::models {

namespace nn = torch::nn;

std::string torch_config() { return at::show_config(); }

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
