#pragma once
// GridNet's state (internal to models/: gridnet.cpp, the network's files and the weights, and
// gridnet_cache.cpp, the inference cache, include it; LibTorch headers compile slowly).
#include <deque>

#include <torch/torch.h>

#include <fmt/format.h>

#include "models/gridnet.hpp"
#include "models/gridnet_net.hpp"

namespace storm::models {

using torch::Tensor;

inline Tensor from(const std::vector<float>& v, at::IntArrayRef shape) {
  return torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat32).clone();
}
inline Tensor from(const std::vector<int64_t>& v, at::IntArrayRef shape) {
  return torch::from_blob(const_cast<int64_t*>(v.data()), shape, torch::kInt64).clone();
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

}  // namespace storm::models
