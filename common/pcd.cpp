#include "common/pcd.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "common/errors.hpp"

namespace storm::common {

namespace fs = std::filesystem;

namespace {

// LZF (PCL's binary_compressed) turns a 3-byte back reference into at most 264 bytes: data that
// claims to expand further than this is damaged, and is refused before anything is allocated.
constexpr size_t kLzfMaxRatio = 88;

pcl::PCLPointCloud2 cloud_of(const std::vector<PcdPoint>& points) {
  pcl::PCLPointCloud2 cloud;
  const char* names[] = {"x", "y", "z", "intensity", "t", "label"};
  for (uint32_t i = 0; i < 6; ++i) {
    pcl::PCLPointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = i < 5 ? pcl::PCLPointField::FLOAT32 : pcl::PCLPointField::UINT32;
    f.count = 1;
    cloud.fields.push_back(f);
  }
  cloud.height = 1;
  cloud.width = static_cast<uint32_t>(points.size());
  cloud.point_step = 24;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = false;
  cloud.data.resize(points.size() * 24);
  for (size_t i = 0; i < points.size(); ++i) {
    const PcdPoint& p = points[i];
    const float v[5] = {p.x, p.y, p.z, p.intensity, p.t};
    std::memcpy(cloud.data.data() + 24 * i, v, 20);
    std::memcpy(cloud.data.data() + 24 * i + 20, &p.label, 4);
  }
  return cloud;
}

// What the header says, as read here before PCL sees the file.
struct Header {
  std::vector<std::string> fields, types;
  std::vector<int> sizes, counts;
  size_t points = 0, width = 0, height = 0;
  bool has_width = false, has_height = false;
  std::string data;          // ascii | binary | binary_compressed
  size_t data_line = 0;      // its line number
  size_t data_offset = 0;    // the byte after the DATA line
  size_t stride = 0, values = 0;  // bytes and numbers per point
};

int clamped_int(const std::string& v) {
  return static_cast<int>(std::clamp(std::strtol(v.c_str(), nullptr, 10), -1L, 1000000L));
}

Header parse_header(const std::string& bytes, const fs::path& file) {
  Header h;
  size_t pos = 0, line_no = 0;
  while (pos < bytes.size()) {
    const size_t end = std::min(bytes.find('\n', pos), bytes.size());
    std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    std::vector<std::string> vals;
    for (std::string v; ss >> v;) vals.push_back(v);
    // Keys by their first letters, as PCL's reader takes them ("FIELDSX" is FIELDS to it), so
    // that both read the same header.
    const auto is = [&](const char* k) { return key.rfind(k, 0) == 0; };
    if (is("FIELDS") || is("COLUMNS")) h.fields = vals;
    if (is("TYPE")) h.types = vals;
    if (is("SIZE")) {
      h.sizes.clear();
      for (const auto& v : vals) h.sizes.push_back(clamped_int(v));
    }
    if (is("COUNT")) {
      h.counts.clear();
      for (const auto& v : vals) h.counts.push_back(clamped_int(v));
    }
    if (is("POINTS") && !vals.empty()) h.points = std::strtoull(vals[0].c_str(), nullptr, 10);
    if (is("WIDTH") && !vals.empty()) h.width = std::strtoull(vals[0].c_str(), nullptr, 10), h.has_width = true;
    if (is("HEIGHT") && !vals.empty()) h.height = std::strtoull(vals[0].c_str(), nullptr, 10), h.has_height = true;
    if (is("DATA")) {
      h.data = vals.empty() ? "" : vals[0];
      h.data_line = line_no;
      h.data_offset = std::min(pos, bytes.size());
      break;
    }
  }
  return h;
}

// The header's own consistency: the fields the detectors need, sizes a point can have, an
// encoding PCL reads.
void check_header(Header& h, const fs::path& file) {
  const std::string f = file.string();
  if (h.data.empty() || h.fields.empty() || h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size())
    throw ReadError(fmt::format("{}: not a PCD file (needs FIELDS, SIZE, TYPE and DATA lines)", f));
  if (h.fields.size() > 256) throw ReadError(fmt::format("{}: {} FIELDS: allowed at most 256", f, h.fields.size()));
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.counts.size() != h.fields.size())
    throw ReadError(fmt::format("{}: COUNT has {} values for {} FIELDS", f, h.counts.size(), h.fields.size()));
  for (size_t i = 0; i < h.fields.size(); ++i)
    if (h.sizes[i] < 1 || h.sizes[i] > 8 || h.counts[i] < 1 || h.counts[i] > 1024)
      throw ReadError(fmt::format("{}: field {}: SIZE {} COUNT {}: allowed SIZE 1 .. 8, COUNT 1 .. 1024", f,
                                  h.fields[i], h.sizes[i], h.counts[i]));
  if (h.data != "binary" && h.data != "ascii" && h.data != "binary_compressed")
    throw ReadError(fmt::format("{}:{}: DATA {}: allowed ascii, binary, binary_compressed", f, h.data_line, h.data));
  for (size_t i = 0; i < h.fields.size(); ++i) {
    const std::string& n = h.fields[i];
    if ((n == "x" || n == "y" || n == "z" || n == "intensity" || n == "t") && (h.types[i] != "F" || h.sizes[i] != 4))
      throw ReadError(fmt::format("{}: field {} must be float32 (TYPE F, SIZE 4)", f, n));
    h.stride += static_cast<size_t>(h.sizes[i] * h.counts[i]);
    h.values += static_cast<size_t>(h.counts[i]);
  }
  for (const char* n : {"x", "y", "z"})
    if (std::find(h.fields.begin(), h.fields.end(), n) == h.fields.end())
      throw ReadError(fmt::format("{}: no field {} (FIELDS must have x y z)", f, n));
}

uint32_t u32_at(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

// The data must back what the header announces: no allocation from a damaged header, no read past
// the end. ASCII lines are checked here too (PCL's reader takes a word it cannot parse for 0).
void check_data(const Header& h, const std::string& bytes, const fs::path& file) {
  const std::string f = file.string();
  const size_t rest = bytes.size() - h.data_offset;
  if (h.data == "binary_compressed") {
    if (rest < 8) throw ReadError(fmt::format("{}: truncated: no compressed data after DATA", f));
    const size_t packed = u32_at(bytes, h.data_offset), unpacked = u32_at(bytes, h.data_offset + 4);
    if (packed > rest - 8)
      throw ReadError(fmt::format("{}: truncated: {} bytes of compressed data announced, {} in the file", f, packed,
                                  rest - 8));
    if (unpacked != h.points * h.stride || unpacked > kLzfMaxRatio * packed + 64)
      throw ReadError(fmt::format("{}: damaged: {} points of {} bytes announced, the compressed data holds {} bytes "
                                  "in {}",
                                  f, h.points, h.stride, unpacked, packed));
    return;
  }
  const size_t min_bytes = h.data == "binary" ? h.stride : 2 * h.values;  // ascii: a digit and a separator each
  if (h.points > rest / std::max<size_t>(1, min_bytes))
    throw ReadError(
        fmt::format("{}: truncated: {} points announced, the file has {} bytes of data", f, h.points, rest));
  if (h.data == "binary") return;
  std::istringstream in(bytes.substr(h.data_offset));
  std::string line;
  size_t line_no = h.data_line;
  for (size_t p = 0; p < h.points; ++p) {
    if (!std::getline(in, line))
      throw ReadError(fmt::format("{}: truncated: {} points announced, {} found", f, h.points, p));
    ++line_no;
    std::istringstream ss(line);
    float v = 0;
    for (size_t k = 0; k < h.values; ++k)
      if (!(ss >> v)) throw ReadError(fmt::format("{}:{}: expected {} numbers", f, line_no, h.values));
  }
}

}  // namespace

std::string encode_pcd(const std::vector<PcdPoint>& points, PcdData data) {
  const pcl::PCLPointCloud2 cloud = cloud_of(points);
  const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  pcl::PCDWriter writer;
  if (data == PcdData::binary_compressed && !points.empty()) {
    std::ostringstream os;
    if (writer.writeBinaryCompressed(os, cloud, origin, orientation) != 0)
      throw std::runtime_error("PCL's PCDWriter could not compress a scan");
    return os.str();
  }
  std::string out = writer.generateHeaderBinary(cloud, origin, orientation) + "DATA binary\n";
  out.append(reinterpret_cast<const char*>(cloud.data.data()), cloud.data.size());
  return out;
}

std::vector<PcdPoint> read_pcd(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ReadError(fmt::format("{}: cannot read the file", file.string()));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Header h = parse_header(bytes, file);
  check_header(h, file);
  check_data(h, bytes, file);
  if (h.has_width && h.has_height && h.width * h.height != h.points)
    throw ReadError(
        fmt::format("{}: WIDTH {} x HEIGHT {} is not POINTS {}", file.string(), h.width, h.height, h.points));
  // PCL decodes the body (its messages would go to stderr: the errors here say what is wrong).
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, type = 0;
  unsigned int offset = 0;
  std::istringstream stream(bytes);
  const std::string rejected = fmt::format("{}: PCL's PCD reader rejects the file (a damaged header or data)",
                                           file.string());
  try {
    if (reader.readHeader(stream, cloud, origin, orientation, version, type, offset) != 0 ||
        offset != h.data_offset || cloud.width * cloud.height != h.points || cloud.point_step != h.stride)
      throw ReadError(rejected);
    stream.clear();
    stream.seekg(offset);
    const int ok = type == 0 ? reader.readBodyASCII(stream, cloud, version)
                             : reader.readBodyBinary(reinterpret_cast<const unsigned char*>(bytes.data()), cloud,
                                                     version, type == 2, offset);
    if (ok != 0 || cloud.data.size() != h.points * h.stride) throw ReadError(rejected);
  } catch (const ReadError&) {
    throw;
  } catch (const std::exception& e) {  // PCL throws on some damaged headers (std::out_of_range)
    throw ReadError(fmt::format("{} ({})", rejected, e.what()));
  }
  // The fields' places in a point (float32 checked above; a label is read when it is uint32).
  std::map<std::string, int64_t> at = {{"x", -1}, {"y", -1}, {"z", -1}, {"intensity", -1}, {"t", -1}, {"label", -1}};
  for (const auto& f : cloud.fields) {
    const auto it = at.find(f.name);
    if (it == at.end() || it->second >= 0) continue;
    const bool wanted = f.name == "label" ? f.datatype == pcl::PCLPointField::UINT32
                                          : f.datatype == pcl::PCLPointField::FLOAT32;
    if (wanted && f.offset + 4 <= cloud.point_step) it->second = f.offset;
  }
  if (at["x"] < 0 || at["y"] < 0 || at["z"] < 0) throw ReadError(rejected);
  const int64_t ox = at["x"], oy = at["y"], oz = at["z"], oi = at["intensity"], ot = at["t"], ol = at["label"];
  std::vector<PcdPoint> out(h.points);
  const auto get = [](const uint8_t* base, int64_t o, auto& v) {
    if (o >= 0) std::memcpy(&v, base + o, 4);
  };
  for (size_t i = 0; i < h.points; ++i) {
    const uint8_t* base = cloud.data.data() + i * cloud.point_step;
    get(base, ox, out[i].x);
    get(base, oy, out[i].y);
    get(base, oz, out[i].z);
    get(base, oi, out[i].intensity);
    get(base, ot, out[i].t);
    get(base, ol, out[i].label);
  }
  return out;
}

}  // namespace storm::common
