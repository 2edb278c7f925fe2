// GridNet's configuration: its bounds, and the model file's config line (no LibTorch here).
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "models/gridnet.hpp"
#include "models/model_file.hpp"

namespace storm::models {

void GridNetConfig::validate() const {
  if (bev.cells % 8 != 0 || bev.cells < 16 || bev.cells > 1024)
    throw std::invalid_argument(
        fmt::format("gridnet: cells = {}: allowed a multiple of 8 in 16 .. 1024", bev.cells));
  if (!(bev.resolution > 0.01 && bev.resolution <= 2))
    throw std::invalid_argument(fmt::format("gridnet: resolution = {}: allowed 0.01 .. 2 m", bev.resolution));
  if (!(bev.z_min <= bev.z_max - bev.resolution))  // NaN fails too
    throw std::invalid_argument(fmt::format("gridnet: z_min {} m: must lie a cell or more under z_max {} m",
                                            bev.z_min, bev.z_max));
  if (history < 1 || history > 16)
    throw std::invalid_argument(fmt::format("gridnet: history = {}: allowed 1 .. 16 scans", history));
  if (bev.max_points < 1 || bev.max_points > 256)
    throw std::invalid_argument(fmt::format("gridnet: max_points = {}: allowed 1 .. 256", bev.max_points));
  if (pfn_channels < 1 || latent_channels < 1 || velocity_features < 1 || lstm_hidden < 1 ||
      pfn_channels > 1024 || latent_channels > 1024 || velocity_features > 1024 || lstm_hidden > 4096 ||
      width < 2 || width > 256)
    throw std::invalid_argument(
        "gridnet: channel counts: allowed 1 .. 1024 (pfn, latent, velocity), 1 .. 4096 (lstm_hidden), 2 .. 256 "
        "(width)");
  if (temporal != 0 && temporal != 1)
    throw std::invalid_argument(
        fmt::format("gridnet: temporal = {}: allowed 0 (flat LSTM) or 1 (convolutional LSTM)", temporal));
  if (stride < 1 || stride > 10)
    throw std::invalid_argument(fmt::format("gridnet: stride = {}: allowed 1 .. 10 scans", stride));
  if (aligned != 0 && aligned != 1)
    throw std::invalid_argument(fmt::format(
        "gridnet: aligned = {}: allowed 1 (history in the current grid) or 0 (each scan in its own)", aligned));
  if (bev.free_space != 0 && bev.free_space != 1)
    throw std::invalid_argument(fmt::format(
        "gridnet: free_space = {}: allowed 0 (points only) or 1 (and the rays' free space)", bev.free_space));
  if (temporal == 1 && lstm_hidden > 512)
    throw std::invalid_argument(fmt::format(
        "gridnet: a convolutional LSTM of {} state channels: allowed up to 512", lstm_hidden));
  const double lstm_weights = temporal == 1 ? 0.0 : 4.0 * lstm_hidden * (latent_channels * std::pow(bev.cells / 8.0, 2) + lstm_hidden);
  if (lstm_weights > 2e8)  // 0.8 GB of LSTM weights; the shipped model has 3.3 M
    throw std::invalid_argument(fmt::format(
        "gridnet: an LSTM of {:.0f} M weights (latent {} x {} cells, hidden {}): allowed up to 200 M",
        lstm_weights / 1e6, latent_channels, bev.cells / 8, lstm_hidden));
}

std::string config_string(const GridNetConfig& c) {
  return fmt::format(
      "storm-gridnet/2 resolution={} cells={} max_points={} z_min={} z_max={} min_range={} radius={} "
      "history={} "
      "pfn_channels={} latent_channels={} velocity_features={} lstm_hidden={} width={}{}{}{}{}",
      c.bev.resolution, c.bev.cells, c.bev.max_points, c.bev.z_min, c.bev.z_max, c.bev.min_range,
      c.bev.radius, c.history, c.pfn_channels, c.latent_channels, c.velocity_features, c.lstm_hidden, c.width,
      c.temporal == 0 ? "" : fmt::format(" temporal={}", c.temporal), c.aligned == 1 ? "" : " aligned=0",
      c.stride == 1 ? "" : fmt::format(" stride={}", c.stride), c.bev.free_space == 0 ? "" : " free_space=1");
}

GridNetConfig parse_config(const std::string& s, const std::string& file) {
  std::istringstream in(s);
  std::string tag;
  in >> tag;
  if (tag != "storm-gridnet/2")
    throw ModelError(fmt::format("{}: format '{}': expected storm-gridnet/2", file, tag.substr(0, 40)));
  GridNetConfig c;
  c.temporal = 0;  // files without the key hold the flat LSTM (they were written before it existed)
  for (std::string kv; in >> kv;) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos) throw ModelError(fmt::format("{}: bad configuration entry '{}'", file, kv));
    const std::string k = kv.substr(0, eq);
    const double v = std::atof(kv.c_str() + eq + 1);
    if (!(std::abs(v) <= 1e6))  // a damaged file: no integer conversion of huge or NaN values
      throw ModelError(fmt::format("{}: configuration entry '{}': not a number within +-1e6", file, kv.substr(0, 60)));
    if (k == "resolution")
      c.bev.resolution = v;
    else if (k == "cells")
      c.bev.cells = static_cast<int>(v);
    else if (k == "max_points")
      c.bev.max_points = static_cast<int>(v);
    else if (k == "z_min")
      c.bev.z_min = v;
    else if (k == "z_max")
      c.bev.z_max = v;
    else if (k == "min_range")
      c.bev.min_range = v;
    else if (k == "radius")
      c.bev.radius = v;
    else if (k == "history")
      c.history = static_cast<int>(v);
    else if (k == "pfn_channels")
      c.pfn_channels = static_cast<int>(v);
    else if (k == "latent_channels")
      c.latent_channels = static_cast<int>(v);
    else if (k == "velocity_features")
      c.velocity_features = static_cast<int>(v);
    else if (k == "lstm_hidden")
      c.lstm_hidden = static_cast<int>(v);
    else if (k == "temporal")
      c.temporal = static_cast<int>(v);
    else if (k == "stride")  // absent: 1, the only history before it existed
      c.stride = static_cast<int>(v);
    else if (k == "free_space")  // absent: 0, points only, the only input before it existed
      c.bev.free_space = static_cast<int>(v);
    else if (k == "aligned")  // absent: 1, the only input before it existed
      c.aligned = static_cast<int>(v);
    else if (k == "width")  // absent in files before it existed: 32, their size
      c.width = static_cast<int>(v);
    else
      throw ModelError(fmt::format("{}: unknown configuration key '{}'", file, k));
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ModelError(fmt::format("{}: {}", file, e.what()));
  }
  return c;
}

}  // namespace storm::models
