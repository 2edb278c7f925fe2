#include "ros/clouds.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "ros/wire.hpp"

namespace storm::rosio {

namespace {

// sensor_msgs/PointField datatypes.
enum : uint8_t { kInt8 = 1, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

size_t datatype_size(uint8_t t) {
  switch (t) {
    case kInt8: case kUint8: return 1;
    case kInt16: case kUint16: return 2;
    case kInt32: case kUint32: case kFloat32: return 4;
    case kFloat64: return 8;
    default: return 0;
  }
}

const char* datatype_name(uint8_t t) {
  static const char* names[] = {"?", "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  return t <= kFloat64 ? names[t] : "?";
}

template <typename T>
double load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

double load_field(const uint8_t* p, uint8_t type) {
  switch (type) {
    case kInt8: return load<int8_t>(p);
    case kUint8: return load<uint8_t>(p);
    case kInt16: return load<int16_t>(p);
    case kUint16: return load<uint16_t>(p);
    case kInt32: return load<int32_t>(p);
    case kUint32: return load<uint32_t>(p);
    case kFloat32: return load<float>(p);
    default: return load<double>(p);
  }
}

struct PointField {
  uint32_t offset = 0;
  uint8_t type = 0;
};

// How the first point's time value reads beside the header stamp (the header is the scan's start
// unless the value is itself an absolute time, in ns or s).
TimeKind classify_time(const std::string& name, uint8_t type, double v, double header) {
  const bool integer = type != kFloat32 && type != kFloat64;
  const bool epoch = header > 1e6;  // a wall-clock stamp, not a simulation's few seconds
  if (integer)
    return datatype_size(type) == 8 && std::abs(v * 1e-9 - header) < 3600 && (epoch || name == "timestamp")
               ? TimeKind::absolute_ns
               : TimeKind::relative_ns;
  if (epoch && std::abs(v - header) < 3600) return TimeKind::absolute_s;
  if (name == "timestamp" && std::abs(v * 1e-9 - header) < 3600) return TimeKind::absolute_ns;
  return TimeKind::relative_s;
}

double absolute_time(TimeKind kind, double v, double header) {
  switch (kind) {
    case TimeKind::absolute_ns: return v * 1e-9;
    case TimeKind::absolute_s: return v;
    case TimeKind::relative_ns: return header + v * 1e-9;
    case TimeKind::relative_s: return header + v;
    default: return header;
  }
}

float intensity_of(double v) { return static_cast<float>(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 255.0)); }
// A tag or laser line of any numeric type as a byte: out of 0..255 (or NaN) clamped, never cast
// undefined (fuzz_rosbag2 found a float32 `tag` of 3.9e9).
uint8_t byte_of(double v) { return static_cast<uint8_t>(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 255.0)); }
constexpr double kMaxCoordinate = 1e30;  // m: beyond it (and beyond float's range) a coordinate is no return

}  // namespace

const std::vector<std::string>& time_field_names() {
  static const std::vector<std::string> names = {"timestamp", "offset_time", "t", "time", "time_offset", "time_stamp"};
  return names;
}

std::string describe_time(const Cloud& c) {
  static const char* kinds[] = {"none", "absolute ns", "absolute s", "ns since the header stamp",
                                "s since the header stamp"};
  if (c.time_kind == TimeKind::none) return "no per-point time field: each scan is one instant";
  return fmt::format("time field '{}' ({}, {})", c.time_field, c.time_type, kinds[static_cast<int>(c.time_kind)]);
}

// Long: one pass over the PointCloud2 layout (header, fields, data, checks of each), kept whole so
// that every size check sits beside the read it guards.
Cloud decode_pointcloud2(const uint8_t* data, size_t size) {
  WireReader r(data, size);
  Cloud c;
  const WireHeader h = read_header(r);
  c.header_stamp = h.stamp;
  c.frame_id = h.frame_id;
  const auto height = r.get<uint32_t>(), width = r.get<uint32_t>();
  std::map<std::string, PointField> fields;
  const uint32_t nfields = r.count(13);
  for (uint32_t i = 0; i < nfields; ++i) {
    const std::string name = r.string();
    PointField f;
    f.offset = r.get<uint32_t>();
    f.type = r.get<uint8_t>();
    const auto count = r.get<uint32_t>();
    if (datatype_size(f.type) == 0) throw WireError(fmt::format("field '{}' has datatype {}, not 1 .. 8", name, f.type));
    if (count >= 1) fields.emplace(name, f);
  }
  const auto big_endian = r.get<uint8_t>();
  const auto point_step = r.get<uint32_t>(), row_step = r.get<uint32_t>();
  const uint32_t bytes = r.count(1);
  const uint8_t* points = r.bytes(bytes);
  if (big_endian) throw WireError("the data is big-endian (is_bigendian = 1): not supported");
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = fields.find(axis);
    if (it == fields.end()) throw WireError(fmt::format("the cloud has no field '{}'", axis));
    if (it->second.type != kFloat32 && it->second.type != kFloat64)
      throw WireError(fmt::format("field '{}' is {}, not float32 or float64", axis, datatype_name(it->second.type)));
  }
  for (const auto& [name, f] : fields)
    if (static_cast<uint64_t>(f.offset) + datatype_size(f.type) > point_step)
      throw WireError(fmt::format("field '{}' at offset {} does not fit a point of {} bytes", name, f.offset, point_step));
  if (static_cast<uint64_t>(width) * point_step > row_step || static_cast<uint64_t>(height) * row_step > bytes)
    throw WireError(fmt::format("{} x {} points of {} bytes (rows of {}) do not fit the {} data bytes", height,
                                width, point_step, row_step, bytes));
  const auto find = [&](std::initializer_list<const char*> names) -> const PointField* {
    for (const char* n : names)
      if (const auto it = fields.find(n); it != fields.end()) return &it->second;
    return nullptr;
  };
  const PointField *fx = &fields["x"], *fy = &fields["y"], *fz = &fields["z"];
  const PointField* fi = find({"intensity", "reflectivity"});
  const PointField *ftag = find({"tag"}), *fline = find({"line", "ring"});
  const PointField* ft = nullptr;
  for (const auto& n : time_field_names())
    if (const auto it = fields.find(n); it != fields.end()) {
      ft = &it->second;
      c.time_field = n;
      c.time_type = datatype_name(ft->type);
      break;
    }
  c.points.reserve(static_cast<size_t>(width) * height);
  for (uint32_t row = 0; row < height; ++row)
    for (uint32_t col = 0; col < width; ++col) {
      const uint8_t* p = points + static_cast<size_t>(row) * row_step + static_cast<size_t>(col) * point_step;
      const double x = load_field(p + fx->offset, fx->type), y = load_field(p + fy->offset, fy->type),
                   z = load_field(p + fz->offset, fz->type);
      if (!(std::abs(x) < kMaxCoordinate && std::abs(y) < kMaxCoordinate && std::abs(z) < kMaxCoordinate) ||
          (x == 0 && y == 0 && z == 0)) {
        ++c.nan_points;
        continue;
      }
      CloudPoint q{static_cast<float>(x), static_cast<float>(y), static_cast<float>(z),
                   fi ? intensity_of(load_field(p + fi->offset, fi->type)) : 0.f, c.header_stamp};
      if (ftag) q.tag = byte_of(load_field(p + ftag->offset, ftag->type));
      if (fline) q.line = byte_of(load_field(p + fline->offset, fline->type));
      if (ft) {
        const double v = load_field(p + ft->offset, ft->type);
        if (!std::isfinite(v))
          throw WireError(fmt::format("point {}: time field '{}' is {}", c.points.size() + c.nan_points, c.time_field, v));
        if (c.time_kind == TimeKind::none) c.time_kind = classify_time(c.time_field, ft->type, v, c.header_stamp);
        q.time = absolute_time(c.time_kind, v, c.header_stamp);
      }
      c.points.push_back(q);
    }
  if (ft && c.time_kind == TimeKind::none) c.time_kind = TimeKind::relative_s;  // no finite point: nothing to classify
  return c;
}

namespace {

// Skips one value of `type` (a message type or a builtin) in the wire data.
void skip_value(const MsgDefinitions& defs, const MsgField& f, WireReader& r) {
  const auto one = [&]() {
    if (f.type == "string") {
      r.string();
    } else if (f.builtin()) {
      r.bytes(builtin_size(f.type));
    } else {
      for (const auto& sub : defs.spec(f.type).fields) skip_value(defs, sub, r);
    }
  };
  if (f.array == MsgField::kNotArray) return one();
  const uint32_t n = f.array == MsgField::kVariable ? r.count(1) : static_cast<uint32_t>(f.array);
  for (uint32_t i = 0; i < n; ++i) one();
}

}  // namespace

Cloud decode_livox_custom(const MsgDefinitions& defs, const uint8_t* data, size_t size) {
  WireReader r(data, size);
  Cloud c;
  c.time_field = "offset_time";
  c.time_type = "uint32";
  c.time_kind = TimeKind::relative_ns;
  uint64_t timebase = 0;
  bool have_timebase = false, have_points = false;
  for (const MsgField& f : defs.root().fields) {
    if (f.name == "header" && f.type == "std_msgs/Header" && f.array == MsgField::kNotArray) {
      const WireHeader h = read_header(r);
      c.header_stamp = h.stamp;
      c.frame_id = h.frame_id;
    } else if (f.name == "timebase" && f.type == "uint64" && f.array == MsgField::kNotArray) {
      timebase = r.get<uint64_t>();
      have_timebase = true;
    } else if (f.name == "points" && f.array == MsgField::kVariable && !f.builtin()) {
      std::map<std::string, std::pair<size_t, std::string>> at;
      const size_t step = defs.fixed_size(f.type, &at);
      if (step == 0) throw WireError(fmt::format("{}: the points ({}) are not of fixed size", defs.root().type, f.type));
      const auto need = [&](const char* name, const char* type) -> size_t {
        const auto it = at.find(name);
        if (it == at.end() || it->second.second != type)
          throw WireError(fmt::format("{}: {} has no field '{} {}'", defs.root().type, f.type, type, name));
        return it->second.first;
      };
      const size_t ox = need("x", "float32"), oy = need("y", "float32"), oz = need("z", "float32");
      const size_t ot = need("offset_time", "uint32");
      const auto opt = [&](const char* name) -> long {
        const auto it = at.find(name);
        return it != at.end() && it->second.second == "uint8" ? static_cast<long>(it->second.first) : -1;
      };
      const long orf = opt("reflectivity"), otag = opt("tag"), oline = opt("line");
      const uint32_t n = r.count(step);
      const uint8_t* p = r.bytes(static_cast<size_t>(n) * step);
      // The frame's start: the timebase (ns) where there is one, else the header stamp.
      const double base = have_timebase ? static_cast<double>(timebase / 1000000000ULL) +
                                              static_cast<double>(timebase % 1000000000ULL) * 1e-9
                                        : c.header_stamp;
      c.points.reserve(n);
      for (uint32_t i = 0; i < n; ++i, p += step) {
        const float x = static_cast<float>(load<float>(p + ox)), y = static_cast<float>(load<float>(p + oy)),
                    z = static_cast<float>(load<float>(p + oz));
        if (!(std::abs(x) < kMaxCoordinate && std::abs(y) < kMaxCoordinate && std::abs(z) < kMaxCoordinate) ||
          (x == 0 && y == 0 && z == 0)) {
          ++c.nan_points;
          continue;
        }
        CloudPoint q{x, y, z, orf >= 0 ? static_cast<float>(p[orf]) : 0.f, base + load<uint32_t>(p + ot) * 1e-9};
        if (otag >= 0) q.tag = p[otag];
        if (oline >= 0) q.line = p[oline];
        c.points.push_back(q);
      }
      have_points = true;
    } else {
      skip_value(defs, f, r);
    }
  }
  if (!have_points) throw WireError(fmt::format("{}: no 'points' array of fixed-size points", defs.root().type));
  if (have_timebase) c.header_stamp = static_cast<double>(timebase / 1000000000ULL) +
                                      static_cast<double>(timebase % 1000000000ULL) * 1e-9;
  return c;
}

std::vector<uint8_t> encode_livox_pointcloud2(double t0, uint32_t seq, const std::string& frame_id,
                                              const std::vector<LivoxPoint>& points) {
  WireWriter w;
  write_header(w, seq, t0, frame_id);
  w.put<uint32_t>(1);
  w.put(static_cast<uint32_t>(points.size()));
  const struct {
    const char* name;
    uint32_t offset;
    uint8_t type;
  } fields[] = {{"x", 0, kFloat32},   {"y", 4, kFloat32},    {"z", 8, kFloat32},          {"intensity", 12, kFloat32},
                {"tag", 16, kUint8}, {"line", 17, kUint8}, {"timestamp", 18, kFloat64}};
  w.put<uint32_t>(7);
  for (const auto& f : fields) {
    w.string(f.name);
    w.put(f.offset);
    w.put(f.type);
    w.put<uint32_t>(1);
  }
  constexpr uint32_t kStep = 26;
  w.put<uint8_t>(0);
  w.put(kStep);
  w.put(static_cast<uint32_t>(kStep * points.size()));
  w.put(static_cast<uint32_t>(kStep * points.size()));
  uint32_t sec = 0, nsec = 0;
  split_time(t0, sec, nsec);
  const double t0_ns = static_cast<double>(sec) * 1e9 + static_cast<double>(nsec);
  for (const LivoxPoint& p : points) {
    w.put(p.x);
    w.put(p.y);
    w.put(p.z);
    w.put(p.reflectivity);
    w.put(p.tag);
    w.put(p.line);
    w.put(t0_ns + static_cast<double>(p.offset_ns));
  }
  w.put<uint8_t>(1);
  return w.take();
}

std::vector<uint8_t> encode_livox_custom(double t0, uint32_t seq, const std::string& frame_id,
                                         const std::vector<LivoxPoint>& points) {
  WireWriter w;
  write_header(w, seq, t0, frame_id);
  uint32_t sec = 0, nsec = 0;
  split_time(t0, sec, nsec);
  w.put(static_cast<uint64_t>(sec) * 1000000000ULL + nsec);
  w.put(static_cast<uint32_t>(points.size()));
  w.put<uint8_t>(0);
  for (int i = 0; i < 3; ++i) w.put<uint8_t>(0);
  w.put(static_cast<uint32_t>(points.size()));
  for (const LivoxPoint& p : points) {
    w.put(p.offset_ns);
    w.put(p.x);
    w.put(p.y);
    w.put(p.z);
    w.put(static_cast<uint8_t>(std::clamp(std::lround(p.reflectivity), 0L, 255L)));
    w.put(p.tag);
    w.put(p.line);
  }
  return w.take();
}

}  // namespace storm::rosio
