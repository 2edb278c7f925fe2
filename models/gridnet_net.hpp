#pragma once
// GridNet's LibTorch modules (internal to models/: gridnet.cpp and gridnet_net.cpp include it, and
// nothing else should: LibTorch headers compile slowly). Two temporal parts share one interface:
//   temporal 0 ("lstm", the first shipped model): a 256-wide LSTM over the flattened 14 x 14
//     latent of each scan, a linear layer back, a decoder with skips from every scan's encoder;
//   temporal 1 ("convlstm", the default): a convolutional LSTM over the 28 x 28 feature maps of
//     the aligned scans (space kept in the state: MotionBEV's, 4DMOS's and LiDAR-MOS's lesson),
//     a decoder with skips from every scan's 56 x 56 features and full-resolution canvases.
#include <memory>

#include <torch/torch.h>

#include "models/gridnet.hpp"

namespace storm::models::net {

/// One scan's (or a batch of scans') encodings, what the inference cache keeps per scan.
struct Enc {
  torch::Tensor canvas;  // [n, C (+1 with free_space), g, g]: the pillar canvas (and the free space)
  torch::Tensor a;       // [n, W, g/2, g/2]
  torch::Tensor b;       // [n, 2W, g/4, g/4]
  torch::Tensor z;       // lstm: [n, L, g/8, g/8]; convlstm: the input half of the gates [n, 4H, g/4, g/4]
};

/// The convolutional LSTM's state after some scans of a history (inference only): the cell, the
/// hidden state, and the hidden state's half of the next step's gates, gh(h) (undefined before the
/// first scan). Every scan but the newest is known before the newest arrives, so GridNet::prepare
/// runs those steps between scans and the answer runs only the last one and the decoder.
struct LstmState {
  torch::Tensor cell, h, gh;
  // The decoder's skips from the older scans, with the biases: their share of the 1x1 mixing
  // convolutions at half and full resolution (mix, fuse), which are sums over input channels.
  torch::Tensor mix_old, fuse_old;
};

struct Base : torch::nn::Module {
  /// feats [n, 9, N, P], mask [n, 1, N, P], cells [n, P] (g*g = padding), free [n, 1, g, g] (free_space
  /// 1; else undefined): one more canvas channel.
  virtual Enc encode(const torch::Tensor& feats, const torch::Tensor& mask, const torch::Tensor& cells,
                     const torch::Tensor& free) = 0;
  /// Encodings of B samples x T scans (scan-major within a sample), velocities [B, T, 3] ->
  /// logits [B, g*g].
  virtual torch::Tensor decode(const Enc& e, const torch::Tensor& vel, int64_t B) = 0;
  /// Whether the temporal part runs step by step (recur, then finish); else decode only.
  [[nodiscard]] virtual bool steps() const { return false; }
  /// One sample's LSTM over the T - 1 older scans' encodings (oldest first) with their velocities
  /// (each [1, 3]), from the zero state; the state's gh is computed for the next step, and the
  /// older scans' shares of the decoder's skips.
  virtual LstmState recur(const std::vector<const Enc*>& older, const std::vector<torch::Tensor>& vel);
  /// The last step from `state` with the newest scan's encoding and velocity, then the decoder:
  /// logits [1, g*g]. recur then finish gives decode's answer to float rounding (1e-6: the
  /// velocity MLP runs per scan, the skips' convolutions in two sums).
  virtual torch::Tensor finish(const LstmState& state, const Enc& newest, const torch::Tensor& vel_last);
};

/// The network of a configuration (its `temporal` picks the kind).
std::shared_ptr<Base> make(const GridNetConfig& c);

}  // namespace storm::models::net
