#include "ros/msg_def.hpp"

#include <algorithm>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nettle/md5.h>

#include "ros/wire.hpp"

namespace storm::rosio {

namespace {

// ros/msg/*.msg, embedded by CMake: {"pkg/Type", "text"}.
#include "ros_messages.inc"

const std::string kSeparator(80, '=');

const std::set<std::string>& builtins() {
  static const std::set<std::string> b = {"bool",   "byte",   "char",    "int8",    "uint8",  "int16",
                                          "uint16", "int32",  "uint32",  "int64",   "uint64", "float32",
                                          "float64", "string", "time",   "duration"};
  return b;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::string package_of(const std::string& type) {
  const size_t slash = type.find('/');
  return slash == std::string::npos ? "" : type.substr(0, slash);
}

// One section's lines into a spec; `where` names the definition for errors.
MsgSpec parse_spec(const std::string& type, const std::string& text, const std::string& where) {
  MsgSpec spec;
  spec.type = type;
  spec.text = text;
  std::istringstream in(text);
  std::string raw;
  for (int lineno = 1; std::getline(in, raw); ++lineno) {
    const size_t eq = raw.find('=');
    const size_t hash = raw.find('#');
    const std::string line = trim(raw.substr(0, eq != std::string::npos && (hash == std::string::npos || eq < hash) ? std::string::npos : hash));
    if (line.empty()) continue;
    const size_t sp = line.find_first_of(" \t");
    if (sp == std::string::npos)
      throw WireError(fmt::format("{}: {} line {}: '{}' is not 'type name'", where, type, lineno, line));
    std::string ftype = line.substr(0, sp);
    std::string rest = trim(line.substr(sp));
    if (const size_t e = rest.find('='); e != std::string::npos) {
      std::string value = trim(rest.substr(e + 1));
      if (ftype != "string")
        if (const size_t h = value.find('#'); h != std::string::npos) value = trim(value.substr(0, h));
      spec.constants.push_back(fmt::format("{} {}={}", ftype, trim(rest.substr(0, e)), value));
      continue;
    }
    MsgField f;
    f.name = rest;
    if (f.name.empty() || f.name.find_first_of(" \t") != std::string::npos)
      throw WireError(fmt::format("{}: {} line {}: '{}' is not 'type name'", where, type, lineno, line));
    if (const size_t br = ftype.find('['); br != std::string::npos) {
      const std::string len = ftype.substr(br + 1, ftype.size() - br - 2);
      if (ftype.back() != ']' || len.find_first_not_of("0123456789") != std::string::npos || len.size() > 6)
        throw WireError(fmt::format("{}: {} line {}: '{}' is not an array type", where, type, lineno, ftype));
      f.array = len.empty() ? MsgField::kVariable : std::stoi(len);
      ftype = ftype.substr(0, br);
    }
    if (builtins().count(ftype))
      f.type = ftype;
    else if (ftype == "Header")
      f.type = "std_msgs/Header";
    else if (ftype.find('/') == std::string::npos)
      f.type = package_of(type) + "/" + ftype;
    else
      f.type = ftype;
    spec.fields.push_back(f);
  }
  return spec;
}

std::string md5_hex(const std::string& text) {
  md5_ctx ctx;
  md5_init(&ctx);
  md5_update(&ctx, text.size(), reinterpret_cast<const uint8_t*>(text.data()));
  uint8_t digest[MD5_DIGEST_SIZE];
  md5_digest(&ctx, MD5_DIGEST_SIZE, digest);
  std::string hex;
  for (uint8_t b : digest) hex += fmt::format("{:02x}", b);
  return hex;
}

}  // namespace

bool MsgField::builtin() const { return builtins().count(type) > 0; }

size_t builtin_size(const std::string& type) {
  static const std::map<std::string, size_t> sizes = {
      {"bool", 1},  {"byte", 1},   {"char", 1},    {"int8", 1},    {"uint8", 1},   {"int16", 2},
      {"uint16", 2}, {"int32", 4}, {"uint32", 4},  {"int64", 8},   {"uint64", 8},  {"float32", 4},
      {"float64", 8}, {"time", 8}, {"duration", 8}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

MsgDefinitions MsgDefinitions::parse(const std::string& datatype, const std::string& definition) {
  MsgDefinitions d;
  d.root_ = datatype;
  std::string type = datatype, text;
  const auto flush = [&] {
    if (d.specs_.count(type)) throw WireError(fmt::format("{}: the definition holds {} twice", datatype, type));
    d.specs_.emplace(type, parse_spec(type, text, datatype));
    d.order_.push_back(type);
  };
  std::istringstream in(definition);
  std::string line;
  while (std::getline(in, line)) {
    if (trim(line) == kSeparator) {
      flush();
      text.clear();
      if (!std::getline(in, line) || line.rfind("MSG: ", 0) != 0)
        throw WireError(fmt::format("{}: a section after '====' must start 'MSG: pkg/Type'", datatype));
      type = trim(line.substr(5));
      continue;
    }
    text += line + "\n";
  }
  flush();
  // Every message type a field names must be defined, no type may contain itself (ROS has no
  // recursive messages), and nesting stops at kMaxDepth (the walks over types recurse).
  for (const auto& [t, spec] : d.specs_)
    for (const auto& f : spec.fields)
      if (!f.builtin() && !d.specs_.count(f.type))
        throw WireError(fmt::format("{}: field '{}' of {} has type {}, which the definition does not hold",
                                    datatype, f.name, t, f.type));
  constexpr int kMaxDepth = 32;
  std::map<std::string, int> state;  // 1: being walked, 2: done
  std::function<void(const std::string&, int)> walk = [&](const std::string& t, int depth) {
    if (depth > kMaxDepth) throw WireError(fmt::format("{}: types nested deeper than {}", datatype, kMaxDepth));
    int& st = state[t];
    if (st == 2) return;
    if (st == 1) throw WireError(fmt::format("{}: type {} contains itself", datatype, t));
    st = 1;
    for (const auto& f : d.specs_.at(t).fields)
      if (!f.builtin()) walk(f.type, depth + 1);
    state[t] = 2;
  };
  walk(d.root_, 0);
  return d;
}

const char* shipped_text(const std::string& type) {
  for (const auto& [name, text] : kShippedMessages)
    if (type == name) return text;
  return nullptr;
}

MsgDefinitions MsgDefinitions::assemble(const std::string& datatype,
                                        const std::function<std::string(const std::string&)>& text_of) {
  std::string full = text_of(datatype);
  std::set<std::string> seen = {datatype};
  std::function<void(const std::string&)> add_deps = [&](const std::string& type) {
    for (const auto& f : parse_spec(type, text_of(type), type).fields) {
      if (f.builtin() || !seen.insert(f.type).second) continue;
      full += kSeparator + "\nMSG: " + f.type + "\n" + text_of(f.type);
      add_deps(f.type);
    }
  };
  add_deps(datatype);
  return parse(datatype, full);
}

const MsgDefinitions& MsgDefinitions::shipped(const std::string& datatype) {
  static std::mutex mutex;
  static std::map<std::string, MsgDefinitions> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = cache.find(datatype); it != cache.end()) return it->second;
  const auto text_of = [](const std::string& type) -> std::string {
    if (const char* text = shipped_text(type)) return text;
    throw WireError(fmt::format("{} is not one of the message types in ros/msg/", type));
  };
  // As gencpp writes it.
  return cache.emplace(datatype, assemble(datatype, text_of)).first->second;
}

const MsgSpec& MsgDefinitions::spec(const std::string& type) const {
  const auto it = specs_.find(type);
  if (it == specs_.end()) throw WireError(fmt::format("{}: the definition does not hold {}", root_, type));
  return it->second;
}

std::string MsgDefinitions::md5(const std::string& type) const {
  const MsgSpec& s = spec(type);
  std::string text;
  for (const auto& c : s.constants) text += c + "\n";
  for (const auto& f : s.fields) {
    if (f.builtin()) {
      const std::string suffix =
          f.array == MsgField::kNotArray ? "" : f.array == MsgField::kVariable ? "[]" : fmt::format("[{}]", f.array);
      text += f.type + suffix + " " + f.name + "\n";
    } else {
      text += md5(f.type) + " " + f.name + "\n";
    }
  }
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return md5_hex(text);
}

std::string MsgDefinitions::full_text() const {
  std::string out;
  for (const auto& t : order_) {
    if (t != root_) out += kSeparator + "\nMSG: " + t + "\n";
    out += specs_.at(t).text;
  }
  return out;
}

size_t MsgDefinitions::fixed_size(const std::string& type,
                                  std::map<std::string, std::pair<size_t, std::string>>* offsets) const {
  size_t at = 0;
  for (const auto& f : spec(type).fields) {
    if (f.array == MsgField::kVariable) return 0;
    const size_t one = f.builtin() ? builtin_size(f.type) : fixed_size(f.type);
    if (one == 0) return 0;
    if (offsets && f.array == MsgField::kNotArray) (*offsets)[f.name] = {at, f.type};
    at += one * static_cast<size_t>(f.array == MsgField::kNotArray ? 1 : f.array);
  }
  return at;
}

}  // namespace storm::rosio
