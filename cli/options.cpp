#include "cli/options.hpp"

#include <fmt/format.h>

namespace storm::cli {

VerbOptions::VerbOptions(const std::string& name, const std::string& help) : opts_(name, help) {
  opts_.add_options()("h,help", "show this help");
}

cxxopts::OptionAdder VerbOptions::add() { return opts_.add_options(); }

void VerbOptions::positional(const std::string& option, const std::string& shown) {
  opts_.parse_positional({option});
  opts_.positional_help(shown);
}

std::optional<cxxopts::ParseResult> VerbOptions::parse(int argc, char** argv) {
  auto r = opts_.parse(argc, argv);
  if (r.count("help")) {
    fmt::print("{}\n", opts_.help());
    return std::nullopt;
  }
  return r;
}

std::vector<std::string> positionals(const cxxopts::ParseResult& r, const std::string& option) {
  if (!r.count(option)) return {};
  return r[option].as<std::vector<std::string>>();
}

std::string one_positional(const cxxopts::ParseResult& r, const std::string& option, const std::string& missing) {
  const auto v = positionals(r, option);
  if (v.size() != 1) throw UsageError(missing);
  return v.front();
}

double seconds_flag(double s) {
  if (!(s >= 0.1 && s <= 3600)) throw UsageError(fmt::format("--seconds {}: allowed 0.1 <= seconds <= 3600 (at least one frame)", s));
  return s;
}

double seconds_or_scenario(const cxxopts::ParseResult& r) {
  return r.count("seconds") ? seconds_flag(r["seconds"].as<double>()) : 0.0;
}

std::vector<uint64_t> seeds_flag(const std::string& s) {
  std::vector<uint64_t> out;
  for (const auto& v : harness::split_list(s)) {
    if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || v.size() > 18)
      throw UsageError(fmt::format("--seeds {}: '{}' is not a seed (a whole number >= 0)", s, v));
    out.push_back(std::stoull(v));
  }
  return out;
}

std::optional<uint64_t> seed_flag(const cxxopts::ParseResult& r) {
  if (r.count("seed")) return r["seed"].as<uint64_t>();
  return std::nullopt;
}

std::optional<double> z_min_flag(const cxxopts::ParseResult& r) {
  if (!r.count("z-min")) return std::nullopt;
  const double z = r["z-min"].as<double>();
  if (!(z >= -5 && z <= 2)) throw UsageError(fmt::format("--z-min {}: allowed -5 .. 2 m (above the floor)", z));
  return z;
}

harness::SpecOptions spec_options(const cxxopts::ParseResult& r) {
  harness::SpecOptions so;
  if (r.count("detector-config")) so.config_file = r["detector-config"].as<std::string>();
  if (r.count("exec-timeout")) so.exec_timeout = harness::exec_timeout_flag(r["exec-timeout"].as<double>());
  return so;
}

}  // namespace storm::cli
