// GridNet's two networks (gridnet_net.hpp): the paper's LSTM over a flattened latent, and the
// convolutional LSTM that keeps space in the temporal state.
#include "models/gridnet_net.hpp"

namespace storm::models::net {

namespace nn = torch::nn;
using torch::Tensor;

namespace {

// PointPillars' pillar feature net and scatter: a 1x1 convolution over the points' 9 features,
// ReLU, max over the points of each pillar, each pillar's vector to its cell of the canvas.
Tensor pillar_canvas(nn::Conv2d& pfn, int channels, int g, const Tensor& feats, const Tensor& mask,
                     const Tensor& cells, const Tensor& free) {
  const int64_t n = feats.size(0), P = feats.size(3);
  Tensor x = torch::relu(pfn->forward(feats)) * mask;  // padded points -> 0, below every real ReLU output
  x = std::get<0>(x.max(2));                           // [n, C, P]
  Tensor canvas = torch::zeros({n, channels, static_cast<int64_t>(g) * g + 1}, x.options());
  canvas = canvas.scatter(2, cells.unsqueeze(1).expand({n, channels, P}), x);
  canvas = canvas.narrow(2, 0, static_cast<int64_t>(g) * g).view({n, channels, g, g});
  return free.defined() ? torch::cat({canvas, free}, 1) : canvas;  // free space: one more channel
}

// temporal 0: the first shipped model's network (models/README.md, "The network", v1).
struct LstmNet : Base {
  GridNetConfig c;
  int g, g8;
  nn::Conv2d pfn{nullptr}, e1{nullptr}, e2{nullptr}, e3{nullptr}, fuse{nullptr}, head{nullptr};
  nn::Linear vel1{nullptr}, vel2{nullptr}, fc{nullptr};
  nn::LSTM lstm{nullptr};
  nn::ConvTranspose2d d3{nullptr}, d2{nullptr}, d1{nullptr};

  explicit LstmNet(const GridNetConfig& cfg) : c(cfg), g(cfg.bev.cells), g8(cfg.bev.cells / 8) {
    const int P = c.pfn_channels, C = P + c.bev.free_space, L = c.latent_channels, T = c.history, W = c.width;
    // C: the canvas's channels, the pillar features' P and the free space's one when there
    pfn = register_module("pfn", nn::Conv2d(nn::Conv2dOptions(kPointFeatures, P, 1)));
    e1 = register_module("e1", nn::Conv2d(nn::Conv2dOptions(C, W, 3).stride(2).padding(1)));
    e2 = register_module("e2", nn::Conv2d(nn::Conv2dOptions(W, 2 * W, 3).stride(2).padding(1)));
    e3 = register_module("e3", nn::Conv2d(nn::Conv2dOptions(2 * W, L, 3).stride(2).padding(1)));
    vel1 = register_module("vel1", nn::Linear(3, c.velocity_features));
    vel2 = register_module("vel2", nn::Linear(c.velocity_features, c.velocity_features));
    lstm = register_module(
        "lstm",
        nn::LSTM(nn::LSTMOptions(L * g8 * g8 + c.velocity_features, c.lstm_hidden).batch_first(true)));
    fc = register_module("fc", nn::Linear(c.lstm_hidden, L * g8 * g8));
    d3 = register_module(
        "d3", nn::ConvTranspose2d(nn::ConvTranspose2dOptions(L + T * L, W, 4).stride(2).padding(1)));
    d2 = register_module(
        "d2", nn::ConvTranspose2d(nn::ConvTranspose2dOptions(W + T * 2 * W, W, 4).stride(2).padding(1)));
    d1 = register_module(
        "d1", nn::ConvTranspose2d(nn::ConvTranspose2dOptions(W + T * W, W / 2, 4).stride(2).padding(1)));
    fuse = register_module("fuse", nn::Conv2d(nn::Conv2dOptions(W / 2 + T * C, W, 1)));
    head = register_module("head", nn::Conv2d(nn::Conv2dOptions(W, 1, 1)));
  }

  Enc encode(const Tensor& feats, const Tensor& mask, const Tensor& cells, const Tensor& free) override {
    Enc e;
    e.canvas = pillar_canvas(pfn, c.pfn_channels, g, feats, mask, cells, free);
    e.a = torch::relu(e1->forward(e.canvas));
    e.b = torch::relu(e2->forward(e.a));
    e.z = torch::relu(e3->forward(e.b));
    return e;
  }
  Tensor decode(const Enc& e, const Tensor& vel, int64_t B) override {
    const int64_t T = c.history, L = c.latent_channels, W = c.width;
    const Tensor lat = e.z.reshape({B, T, -1});
    const Tensor v = torch::relu(vel2->forward(torch::relu(vel1->forward(vel))));
    const Tensor out = std::get<0>(lstm->forward(torch::cat({lat, v}, 2)));
    const Tensor h = out.select(1, T - 1);
    Tensor x = torch::relu(fc->forward(h)).view({B, L, g8, g8});
    x = torch::relu(d3->forward(torch::cat({x, e.z.reshape({B, T * L, g8, g8})}, 1)));
    x = torch::relu(d2->forward(torch::cat({x, e.b.reshape({B, T * 2 * W, 2 * g8, 2 * g8})}, 1)));
    x = torch::relu(d1->forward(torch::cat({x, e.a.reshape({B, T * W, 4 * g8, 4 * g8})}, 1)));
    x = torch::relu(fuse->forward(torch::cat({x, e.canvas.reshape({B, -1, g, g})}, 1)));
    return head->forward(x).view({B, static_cast<int64_t>(g) * g});
  }
};

// temporal 1: a convolutional LSTM (hidden H = lstm_hidden channels) over the T scans' 1/4
// resolution maps. The gates' input half (a 3x3 convolution of the scan's map) is computed in
// encode, so the inference cache keeps it per scan; the body velocity's MLP embedding enters
// every gate as a per-channel offset (a spatially constant input). The decoder goes back up with
// the newest state, every scan's 1/2 resolution features and every scan's pillar canvas.
struct ConvLstmNet : Base {
  GridNetConfig c;
  int g, H;
  nn::Conv2d pfn{nullptr}, e1{nullptr}, e2{nullptr}, gx{nullptr}, gh{nullptr}, mix{nullptr}, fuse{nullptr},
      head{nullptr};
  nn::Linear vel1{nullptr}, vel2{nullptr};
  nn::ConvTranspose2d up2{nullptr}, up1{nullptr};

  explicit ConvLstmNet(const GridNetConfig& cfg) : c(cfg), g(cfg.bev.cells), H(cfg.lstm_hidden) {
    const int P = c.pfn_channels, C = P + c.bev.free_space, T = c.history, W = c.width;
    // C: the canvas's channels, the pillar features' P and the free space's one when there
    pfn = register_module("pfn", nn::Conv2d(nn::Conv2dOptions(kPointFeatures, P, 1)));
    e1 = register_module("e1", nn::Conv2d(nn::Conv2dOptions(C, W, 3).stride(2).padding(1)));
    e2 = register_module("e2", nn::Conv2d(nn::Conv2dOptions(W, 2 * W, 3).stride(2).padding(1)));
    gx = register_module("gx", nn::Conv2d(nn::Conv2dOptions(2 * W, 4 * H, 3).padding(1)));
    gh = register_module("gh", nn::Conv2d(nn::Conv2dOptions(H, 4 * H, 3).padding(1).bias(false)));
    vel1 = register_module("vel1", nn::Linear(3, c.velocity_features));
    vel2 = register_module("vel2", nn::Linear(c.velocity_features, 4 * H));
    up2 = register_module("up2", nn::ConvTranspose2d(nn::ConvTranspose2dOptions(H, W, 4).stride(2).padding(1)));
    mix = register_module("mix", nn::Conv2d(nn::Conv2dOptions(W + T * W, W, 1)));
    up1 = register_module("up1",
                          nn::ConvTranspose2d(nn::ConvTranspose2dOptions(W, W / 2, 4).stride(2).padding(1)));
    fuse = register_module("fuse", nn::Conv2d(nn::Conv2dOptions(W / 2 + T * C, W, 1)));
    head = register_module("head", nn::Conv2d(nn::Conv2dOptions(W, 1, 1)));
    torch::NoGradGuard ng;  // forget gates start open (bias +1), the usual LSTM initialisation
    gx->bias.narrow(0, H, H).fill_(1.0);
  }

  Enc encode(const Tensor& feats, const Tensor& mask, const Tensor& cells, const Tensor& free) override {
    Enc e;
    e.canvas = pillar_canvas(pfn, c.pfn_channels, g, feats, mask, cells, free);
    e.a = torch::relu(e1->forward(e.canvas));
    e.b = torch::relu(e2->forward(e.a));
    e.z = gx->forward(e.b);
    return e;
  }
  Tensor decode(const Enc& e, const Tensor& vel, int64_t B) override {
    const int64_t T = c.history, g4 = g / 4;
    const Tensor gxs = e.z.view({B, T, 4 * H, g4, g4});
    const Tensor v = vel2->forward(torch::relu(vel1->forward(vel)));  // [B, T, 4H]
    Tensor h = torch::zeros({B, H, g4, g4}, e.z.options()), cell = torch::zeros_like(h);
    for (int64_t t = 0; t < T; ++t) {
      Tensor gates = gxs.select(1, t) + v.select(1, t).view({B, 4 * H, 1, 1});
      if (t > 0) gates = gates + gh->forward(h);  // h is zero before the first scan
      const auto q = gates.chunk(4, 1);           // input, forget, output, candidate
      cell = torch::sigmoid(q[1]) * cell + torch::sigmoid(q[0]) * torch::tanh(q[3]);
      h = torch::sigmoid(q[2]) * torch::tanh(cell);
    }
    return up(h, e, B);
  }
  // The decoder: the hidden state up to the full grid, with the skips of every scan.
  Tensor up(const Tensor& h, const Enc& e, int64_t B) {
    const int64_t T = c.history, W = c.width, g2 = g / 2;
    Tensor x = torch::relu(up2->forward(h));
    x = torch::relu(mix->forward(torch::cat({x, e.a.reshape({B, T * W, g2, g2})}, 1)));
    x = torch::relu(up1->forward(x));
    x = torch::relu(fuse->forward(torch::cat({x, e.canvas.reshape({B, -1, g, g})}, 1)));
    return head->forward(x).view({B, static_cast<int64_t>(g) * g});
  }

  [[nodiscard]] bool steps() const override { return true; }
  // One step of decode's loop for one sample, its velocity's gates computed alone.
  LstmState step(const LstmState& s, const Tensor& z, const Tensor& vel) {
    Tensor gates = z + vel2->forward(torch::relu(vel1->forward(vel))).view({1, 4 * H, 1, 1});
    if (s.gh.defined()) gates = gates + s.gh;
    const auto q = gates.chunk(4, 1);
    LstmState o;
    o.cell = torch::sigmoid(q[1]) * s.cell + torch::sigmoid(q[0]) * torch::tanh(q[3]);
    o.h = torch::sigmoid(q[2]) * torch::tanh(o.cell);
    return o;
  }
  // A 1x1 convolution's weights [out, in, 1, 1] split by input channel: the first `head` channels
  // with the last `tail` (the newest scan's share), and the ones between (the older scans').
  static Tensor newest_weights(const Tensor& w, int64_t head, int64_t tail) {
    return torch::cat({w.narrow(1, 0, head), w.narrow(1, w.size(1) - tail, tail)}, 1);
  }
  static Tensor older_weights(const Tensor& w, int64_t head, int64_t tail) {
    return w.narrow(1, head, w.size(1) - head - tail);
  }
  static Tensor older_share(nn::Conv2d& conv, int64_t head, int64_t tail, const std::vector<Tensor>& maps) {
    if (maps.empty()) return conv->bias.view({1, -1, 1, 1});
    return torch::conv2d(torch::cat(maps, 1), older_weights(conv->weight, head, tail), conv->bias);
  }
  LstmState recur(const std::vector<const Enc*>& older, const std::vector<Tensor>& vel) override {
    const int64_t W = c.width, C = c.pfn_channels + c.bev.free_space;
    LstmState s;
    s.cell = torch::zeros({1, H, g / 4, g / 4});
    std::vector<Tensor> a, canvas;
    for (size_t t = 0; t < older.size(); ++t) {
      s = step(s, older[t]->z, vel[t]);
      a.push_back(older[t]->a);
      canvas.push_back(older[t]->canvas);
    }
    if (s.h.defined()) s.gh = gh->forward(s.h);
    s.mix_old = older_share(mix, W, W, a);
    s.fuse_old = older_share(fuse, W / 2, C, canvas);
    return s;
  }
  Tensor finish(const LstmState& s, const Enc& newest, const Tensor& vel_last) override {
    const int64_t W = c.width, C = c.pfn_channels + c.bev.free_space;
    const Tensor h = step(s, newest.z, vel_last).h;
    Tensor x = torch::relu(up2->forward(h));
    x = torch::relu(torch::conv2d(torch::cat({x, newest.a}, 1), newest_weights(mix->weight, W, W)) + s.mix_old);
    x = torch::relu(up1->forward(x));
    x = torch::relu(torch::conv2d(torch::cat({x, newest.canvas}, 1), newest_weights(fuse->weight, W / 2, C)) +
                    s.fuse_old);
    return head->forward(x).view({1, static_cast<int64_t>(g) * g});
  }
};

}  // namespace

LstmState Base::recur(const std::vector<const Enc*>&, const std::vector<Tensor>&) {
  throw std::logic_error("gridnet: this network's temporal part does not run step by step");
}
Tensor Base::finish(const LstmState&, const Enc&, const Tensor&) {
  throw std::logic_error("gridnet: this network's temporal part does not run step by step");
}

std::shared_ptr<Base> make(const GridNetConfig& c) {
  if (c.temporal == 0) return std::make_shared<LstmNet>(c);
  return std::make_shared<ConvLstmNet>(c);
}

}  // namespace storm::models::net
