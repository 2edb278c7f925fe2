#pragma once
// GridNet test helpers: a small network for fast tests.
#include "models/gridnet.hpp"

namespace storm::test {

// 16 x 16 cells of 0.5 m, a few channels: trains and infers in milliseconds.
inline models::GridNetConfig tiny_gridnet() {
  models::GridNetConfig c;
  c.bev.cells = 16;
  c.bev.resolution = 0.5;
  c.bev.radius = 4.0;
  c.bev.max_points = 4;
  c.pfn_channels = 8;
  c.latent_channels = 4;
  c.velocity_features = 4;
  c.lstm_hidden = 16;
  return c;
}

}  // namespace storm::test
