#include "ros/cdr.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "ros/wire.hpp"

namespace storm::rosio {

namespace {

// ros/msg2/*.msg, embedded by CMake: {"pkg/Type", "text"} (ROS 2's texts where they differ).
#include "ros_messages2.inc"

const std::string kSeparator(80, '=');

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

// One line of a ROS 2 .msg text in the form the ROS 1 parser takes.
std::string normalize_line(const std::string& raw, const std::string& type, int lineno) {
  std::string line = raw;
  const size_t hash = line.find('#');
  std::string body = trim(line.substr(0, hash));
  if (body.empty()) return "";
  const size_t sp = body.find_first_of(" \t");
  if (sp == std::string::npos) return body;  // the ROS 1 parser names the error
  std::string ftype = body.substr(0, sp);
  std::string rest = trim(body.substr(sp));
  if (ftype.find("<=") == std::string::npos && rest.find('=') != std::string::npos) return trim(raw);  // a constant
  if (const size_t b = ftype.find("<="); b != std::string::npos) {
    if (ftype.compare(0, 6, "string") == 0 && b == 6) {
      const size_t br = ftype.find('[');
      ftype = "string" + (br == std::string::npos ? "" : ftype.substr(br));
    }
  }
  if (const size_t b = ftype.find("[<="); b != std::string::npos) ftype = ftype.substr(0, b) + "[]";
  if (ftype.compare(0, 7, "wstring") == 0)
    throw WireError(fmt::format("{} line {}: wstring fields are not supported", type, lineno));
  if (const size_t m = ftype.find("/msg/"); m != std::string::npos) ftype.erase(m, 4);
  const size_t name_end = rest.find_first_of(" \t");
  return ftype + " " + rest.substr(0, name_end);  // the default value, if any, dropped
}

std::string normalize(const std::string& type, const std::string& text) {
  std::istringstream in(text);
  std::string line, out, section = type;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    const std::string t = trim(line);
    if (!t.empty() && t.find_first_not_of('=') == std::string::npos && t.size() >= 3) {
      out += kSeparator + "\n";
      continue;
    }
    if (t.rfind("MSG: ", 0) == 0) {
      section = ros1_type_name(trim(t.substr(5)));
      out += "MSG: " + section + "\n";
      continue;
    }
    out += normalize_line(line, section, lineno) + "\n";
  }
  return out;
}

const char* ros2_text(const std::string& type) {
  for (const auto& [name, text] : kShippedMessages2)
    if (type == name) return text;
  return type == "std_msgs/Header" ? nullptr : shipped_text(type);
}

// Reading the source bytes and writing the target, one program at a time.
struct Cursor {
  const uint8_t* data;
  size_t size;
  size_t pos;     // into data
  size_t origin;  // where alignment counts from (CDR: after the encapsulation header)
  bool aligned;   // CDR (aligns) or ROS 1 (packed)
  bool swap;      // big-endian CDR
  void align(size_t a) {
    if (!aligned || a <= 1) return;
    const size_t r = (pos - origin) % a;
    if (r) pos += a - r;
  }
  void need(size_t n, const std::string& what) const {
    if (pos > size || size - pos < n)
      throw WireError(fmt::format("cut short: {} needs {} bytes at byte {}, {} left", what, n, pos,
                                  pos > size ? 0 : size - pos));
  }
  uint32_t u32(const std::string& what) {
    align(4);
    need(4, what);
    uint8_t b[4];
    std::memcpy(b, data + pos, 4);
    if (swap) std::reverse(b, b + 4);
    pos += 4;
    uint32_t v;
    std::memcpy(&v, b, 4);
    return v;
  }
};

struct Out {
  std::vector<uint8_t> bytes;
  size_t origin;
  bool aligned;
  void align(size_t a) {
    if (!aligned || a <= 1) return;
    const size_t r = (bytes.size() - origin) % a;
    if (r) bytes.resize(bytes.size() + a - r, 0);
  }
  void u32(uint32_t v) {
    align(4);
    const size_t at = bytes.size();
    bytes.resize(at + 4);
    std::memcpy(bytes.data() + at, &v, 4);
  }
  void raw(const uint8_t* p, size_t n) { bytes.insert(bytes.end(), p, p + n); }
};

void run(const std::vector<std::vector<CdrTranscoder::Op>>& programs, const std::vector<std::string>& names, int prog,
         Cursor& in, Out& out, bool to_ros1);

void one(const std::vector<std::vector<CdrTranscoder::Op>>& programs, const std::vector<std::string>& names,
         const CdrTranscoder::Op& op, Cursor& in, Out& out, bool to_ros1) {
  using Op = CdrTranscoder::Op;
  switch (op.kind) {
    case Op::scalar: break;  // by the caller, in bulk
    case Op::string: {
      const uint32_t n = in.u32("a string's length");
      in.need(n, "a string");
      size_t len = n;
      if (to_ros1 && len > 0 && in.data[in.pos + len - 1] == 0) --len;  // CDR's NUL
      out.u32(static_cast<uint32_t>(len + (to_ros1 ? 0 : 1)));
      out.raw(in.data + in.pos, len);
      if (!to_ros1) out.bytes.push_back(0);
      in.pos += n;
      break;
    }
    case Op::message: run(programs, names, op.sub, in, out, to_ros1); break;
    case Op::header_seq:
      if (to_ros1) {
        out.u32(0);
      } else {
        in.u32("std_msgs/Header's seq");
      }
      break;
  }
}

void scalars(const CdrTranscoder::Op& op, uint32_t count, Cursor& in, Out& out) {
  const size_t n = static_cast<size_t>(count) * op.size;
  if (count == 0) return;
  in.align(op.size);
  in.need(n, fmt::format("{} scalars of {} bytes", count, op.size));
  out.align(op.size);
  const size_t at = out.bytes.size();
  out.raw(in.data + in.pos, n);
  if (in.swap && op.size > 1)
    for (size_t k = at; k < at + n; k += op.size) std::reverse(out.bytes.begin() + k, out.bytes.begin() + k + op.size);
  in.pos += n;
}

void run(const std::vector<std::vector<CdrTranscoder::Op>>& programs, const std::vector<std::string>& names, int prog,
         Cursor& in, Out& out, bool to_ros1) {
  using Op = CdrTranscoder::Op;
  for (const Op& op : programs[prog]) {
    uint32_t count = 1;
    if (op.array == MsgField::kVariable) {
      count = in.u32(fmt::format("the length of an array in {}", names[prog]));
      const size_t least = op.kind == Op::scalar ? op.size : 1;
      if (in.pos > in.size || (in.size - in.pos) / least < count)
        throw WireError(fmt::format("{}: an array of {} elements runs past the message's end", names[prog], count));
      out.u32(count);
    } else if (op.array >= 0) {
      count = static_cast<uint32_t>(op.array);
    }
    if (op.kind == Op::scalar) {
      scalars(op, count, in, out);
      continue;
    }
    for (uint32_t k = 0; k < count; ++k) one(programs, names, op, in, out, to_ros1);
  }
}

}  // namespace

std::string ros1_type_name(const std::string& t) {
  const size_t m = t.find("/msg/");
  return m == std::string::npos ? t : t.substr(0, m) + t.substr(m + 4);
}

std::string ros2_type_name(const std::string& t) {
  if (t.find("/msg/") != std::string::npos) return t;
  const size_t slash = t.find('/');
  return slash == std::string::npos ? t : t.substr(0, slash) + "/msg" + t.substr(slash);
}

MsgDefinitions parse_ros2_definition(const std::string& type, const std::string& text) {
  const std::string name = ros1_type_name(type);
  return MsgDefinitions::parse(name, normalize(name, text));
}

const MsgDefinitions& ros2_builtin(const std::string& type) {
  static std::mutex mutex;
  static std::map<std::string, MsgDefinitions> cache;
  const std::string name = ros1_type_name(type);
  std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = cache.find(name); it != cache.end()) return it->second;
  const auto text_of = [](const std::string& t) -> std::string {
    if (const char* text = ros2_text(t)) return normalize(t, text);
    throw WireError(fmt::format("{}: no definition of ours (ros/msg2/) and none in the bag", ros2_type_name(t)));
  };
  return cache.emplace(name, MsgDefinitions::assemble(name, text_of)).first->second;
}

namespace {

std::string field_line(const MsgField& f, bool ros1) {
  std::string type = f.type;
  if (ros1 && type == "builtin_interfaces/Time") type = "time";
  if (ros1 && type == "builtin_interfaces/Duration") type = "duration";
  const std::string suffix =
      f.array == MsgField::kNotArray ? "" : f.array == MsgField::kVariable ? "[]" : fmt::format("[{}]", f.array);
  return type + suffix + " " + f.name + "\n";
}

std::string rewrite(const MsgDefinitions& d, bool ros1) {
  std::string out;
  for (const auto& t : d.types()) {
    if (ros1 && t.rfind("builtin_interfaces/", 0) == 0) continue;
    if (t != d.root().type) out += kSeparator + "\nMSG: " + t + "\n";
    if (ros1 && t == "std_msgs/Header") {
      out += "uint32 seq\ntime stamp\nstring frame_id\n";
      continue;
    }
    const MsgSpec& s = d.spec(t);
    for (const auto& c : s.constants) out += c + "\n";
    for (const auto& f : s.fields) out += field_line(f, ros1);
  }
  return out;
}

}  // namespace

MsgDefinitions ros1_equivalent(const MsgDefinitions& ros2) { return MsgDefinitions::parse(ros2.root().type, rewrite(ros2, true)); }

std::string ros2_schema_text(const MsgDefinitions& ros2) { return rewrite(ros2, false); }

CdrTranscoder::CdrTranscoder(const MsgDefinitions& ros2) { compile(ros2, ros2.root().type); }

int CdrTranscoder::compile(const MsgDefinitions& defs, const std::string& type) {
  const auto found = std::find(names_.begin(), names_.end(), type);
  if (found != names_.end()) return static_cast<int>(found - names_.begin());
  const int id = static_cast<int>(programs_.size());
  programs_.emplace_back();
  names_.push_back(type);
  std::vector<Op> prog;
  if (type == "std_msgs/Header") prog.push_back({Op::header_seq, 0, MsgField::kNotArray, -1});
  for (const auto& f : defs.spec(type).fields) {
    Op op{Op::scalar, 0, f.array, -1};
    if (f.type == "string") {
      op.kind = Op::string;
    } else if (f.type == "time" || f.type == "duration") {  // ROS 1 names in a ROS 2 text: two 32-bit fields
      op.size = 4;
      if (f.array != MsgField::kNotArray) throw WireError(fmt::format("{}: arrays of {} are not ROS 2", type, f.type));
      op.array = 2;
    } else if (f.builtin()) {
      op.size = static_cast<uint8_t>(builtin_size(f.type));
    } else {
      op.kind = Op::message;
      op.sub = compile(defs, f.type);
    }
    prog.push_back(op);
  }
  programs_[id] = std::move(prog);
  return id;
}

std::vector<uint8_t> CdrTranscoder::to_ros1(const uint8_t* cdr, size_t size) const {
  if (size < 4) throw WireError(fmt::format("{}: {} bytes, too short for CDR's encapsulation header", names_[0], size));
  if (cdr[0] != 0 || cdr[1] > 1)
    throw WireError(fmt::format("{}: encapsulation {:02x} {:02x} is not plain CDR (00 00 big-endian, 00 01 little-endian; "
                                "XCDR2 and parameter lists are not read)", names_[0], cdr[0], cdr[1]));
  const bool little = cdr[1] == 1;
  constexpr uint16_t probe = 1;
  const bool host_little = *reinterpret_cast<const uint8_t*>(&probe) == 1;
  Cursor in{cdr, size, 4, 4, true, little != host_little};
  Out out{{}, 0, false};
  out.bytes.reserve(size);
  run(programs_, names_, 0, in, out, true);
  if (in.pos < size && size - in.pos > 7)
    throw WireError(fmt::format("{}: {} bytes after the message's end", names_[0], size - in.pos));
  return std::move(out.bytes);
}

std::vector<uint8_t> CdrTranscoder::from_ros1(const uint8_t* ros1, size_t size) const {
  Cursor in{ros1, size, 0, 0, false, false};
  Out out{{0, 1, 0, 0}, 4, true};
  out.bytes.reserve(size + size / 8 + 16);
  run(programs_, names_, 0, in, out, false);
  if (in.pos != size) throw WireError(fmt::format("{}: {} bytes after the message's end", names_[0], size - in.pos));
  return std::move(out.bytes);
}

}  // namespace storm::rosio
