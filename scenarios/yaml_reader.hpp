#pragma once
// Reading one YAML document with the file's name at hand for every message: typed getters with
// ranges, unknown-key checks with a did-you-mean. Used by loader.cpp only.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "scenarios/loader.hpp"

namespace storm::scenarios::detail {

inline size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Reads one YAML document with the file's name at hand for every message.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[nodiscard]] Origin at(const YAML::Node& n) const { return {file_, n.Mark().line + 1}; }
  [[noreturn]] void fail_at(const YAML::Node& n, const std::string& msg) const { fail(at(n), msg); }

  void require_map(const YAML::Node& n, const std::string& where) const {
    if (!n.IsMap()) fail_at(n, fmt::format("{} must be a mapping of keys to values", where));
  }

  /// Every key of `map` must be one of `allowed`.
  void only_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                 const std::string& where) const {
    require_map(map, where);
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string hint;  // the closest allowed key, if within two edits
      size_t best = 3;
      for (const auto& a : allowed)
        if (const size_t d = edit_distance(key, a); d < best) best = d, hint = fmt::format(" (did you mean '{}'?)", a);
      fail_at(it->first,
              fmt::format("unknown key '{}' in {}{}; allowed: {}", key, where, hint, join(allowed)));
    }
  }

  static YAML::Node get(const YAML::Node& map, const std::string& key) {
    const YAML::Node& m = map;
    return m[key];
  }

  double number(const YAML::Node& n, const std::string& name, double lo, double hi, const std::string& unit,
                bool lo_open = false) const {
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail_at(
          n, fmt::format("{} = '{}': expected a number ({})", name, n.IsScalar() ? n.Scalar() : "...", unit));
    }
    if (!std::isfinite(v) || (lo_open ? v <= lo : v < lo) || v > hi)
      fail_at(n,
              fmt::format("{} = {}: allowed {} {} .. {} {}", name, v, lo_open ? "above" : "", lo, hi, unit));
    return v;
  }
  double number(const YAML::Node& map, const std::string& key, const std::string& name, double def, double lo,
                double hi, const std::string& unit, bool lo_open = false) const {
    const YAML::Node n = get(map, key);
    return n ? number(n, name, lo, hi, unit, lo_open) : def;
  }

  int64_t integer(const YAML::Node& n, const std::string& name, int64_t lo, int64_t hi) const {
    int64_t v = 0;
    try {
      v = n.as<int64_t>();
    } catch (const YAML::Exception&) {
      fail_at(n, fmt::format("{} = '{}': expected a whole number", name, n.IsScalar() ? n.Scalar() : "..."));
    }
    if (v < lo || v > hi) fail_at(n, fmt::format("{} = {}: allowed {} .. {}", name, v, lo, hi));
    return v;
  }

  std::string string(const YAML::Node& n, const std::string& name) const {
    if (!n.IsScalar()) fail_at(n, fmt::format("{} must be a text value", name));
    return n.Scalar();
  }
  std::string choice(const YAML::Node& n, const std::string& name,
                     const std::vector<std::string>& allowed) const {
    const std::string v = string(n, name);
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
      fail_at(n, fmt::format("{} = '{}': allowed {}", name, v, join(allowed)));
    return v;
  }
  bool boolean(const YAML::Node& n, const std::string& name) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail_at(n, fmt::format("{} = '{}': expected true or false", name, n.IsScalar() ? n.Scalar() : "..."));
    }
  }

  template <size_t N>
  std::array<double, N> vec(const YAML::Node& n, const std::string& name, double lo, double hi,
                            const std::string& unit) const {
    if (!n.IsSequence() || n.size() != N)
      fail_at(n, fmt::format("{} must be a list of {} numbers ({})", name, N, unit));
    std::array<double, N> v{};
    for (size_t i = 0; i < N; ++i) v[i] = number(n[i], fmt::format("{}[{}]", name, i), lo, hi, unit);
    return v;
  }

  void require_sequence(const YAML::Node& n, const std::string& name) const {
    if (!n.IsSequence()) fail_at(n, fmt::format("{} must be a list", name));
  }

  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// The YAML text of a scenario or suite file, which must be a mapping; syntax errors are
/// ScenarioErrors with the file and line.
YAML::Node parse_yaml(const std::string& text, const std::string& file);
/// The file's text; a ScenarioError when it cannot be read.
std::string read_text(const std::string& path);
/// sensors.camera (camera_loader.cpp).
CameraSpec parse_camera(const Reader& r, const YAML::Node& n);
/// faults (faults_loader.cpp), each window within [0, duration].
std::vector<FaultSpec> parse_faults(const Reader& r, const YAML::Node& n, double duration);

}  // namespace storm::scenarios::detail
