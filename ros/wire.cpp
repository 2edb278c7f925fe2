#include "ros/wire.hpp"

#include <cmath>

#include <fmt/format.h>

namespace storm::rosio {

void WireReader::need(size_t n, const char* what) const {
  if (n > size_ - pos_)
    throw WireError(fmt::format("cut short: {} of {} bytes needed at byte {}, {} left", what, n, pos_, size_ - pos_));
}

double WireReader::time() {
  const auto sec = get<uint32_t>();
  const auto nsec = get<uint32_t>();
  return static_cast<double>(sec) + static_cast<double>(nsec) * 1e-9;
}

std::string WireReader::string() {
  const uint32_t n = count(1);
  const auto* p = bytes(n);
  return std::string(reinterpret_cast<const char*>(p), n);
}

uint32_t WireReader::count(size_t min_element_size) {
  const auto n = get<uint32_t>();
  if (min_element_size && static_cast<uint64_t>(n) * min_element_size > left())
    throw WireError(fmt::format("an array of {} elements at byte {} needs at least {} bytes, {} are left", n,
                                pos_ - 4, static_cast<uint64_t>(n) * min_element_size, left()));
  return n;
}

const uint8_t* WireReader::bytes(size_t n) {
  need(n, "raw bytes");
  const uint8_t* p = data_ + pos_;
  pos_ += n;
  return p;
}

void split_time(double seconds, uint32_t& sec, uint32_t& nsec) {
  if (!(seconds >= 0 && seconds < 4294967295.0))
    throw WireError(fmt::format("time {} s is outside ROS time (0 .. 2^32 s)", seconds));
  auto ns = static_cast<uint64_t>(std::llround(seconds * 1e9));
  sec = static_cast<uint32_t>(ns / 1000000000ULL);
  nsec = static_cast<uint32_t>(ns % 1000000000ULL);
}

void WireWriter::time(double seconds) {
  uint32_t sec = 0, nsec = 0;
  split_time(seconds, sec, nsec);
  put(sec);
  put(nsec);
}

void WireWriter::string(const std::string& s) {
  put(static_cast<uint32_t>(s.size()));
  bytes(s.data(), s.size());
}

void WireWriter::bytes(const void* data, size_t n) {
  const size_t at = out_.size();
  out_.resize(at + n);
  if (n) std::memcpy(out_.data() + at, data, n);
}

WireHeader read_header(WireReader& r) {
  WireHeader h;
  h.seq = r.get<uint32_t>();
  h.stamp = r.time();
  h.frame_id = r.string();
  return h;
}

void write_header(WireWriter& w, uint32_t seq, double stamp, const std::string& frame_id) {
  w.put(seq);
  w.time(stamp);
  w.string(frame_id);
}

}  // namespace storm::rosio
