#pragma once
// The ROS 1 wire format, read and written without ROS: little-endian scalars, time as uint32
// seconds + uint32 nanoseconds, strings and variable-length arrays after a uint32 length. What a
// bag's message records and a topic's frames carry, so that the decoders here are plain code that
// tests and fuzzers reach without a ROS installation.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace storm::rosio {

/// A message that does not decode: cut short, a length past its end, a field of the wrong type.
struct WireError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class WireReader {
 public:
  WireReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  template <typename T>
  T get() {
    static_assert(std::is_arithmetic_v<T>);
    need(sizeof(T), "a number");
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  /// ROS time or duration: seconds (double) from uint32 sec + uint32 nsec.
  double time();
  std::string string();
  /// A variable array's length, checked against the bytes left (each element at least
  /// `min_element_size` bytes), so that a corrupt length is an error and not an allocation.
  uint32_t count(size_t min_element_size);
  /// `n` raw bytes, checked.
  const uint8_t* bytes(size_t n);
  [[nodiscard]] size_t left() const { return size_ - pos_; }
  [[nodiscard]] size_t position() const { return pos_; }

 private:
  void need(size_t n, const char* what) const;
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

class WireWriter {
 public:
  template <typename T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    const size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  /// ROS time from seconds (>= 0): rounded to the nanosecond.
  void time(double seconds);
  void string(const std::string& s);
  void bytes(const void* data, size_t n);
  [[nodiscard]] const std::vector<uint8_t>& data() const { return out_; }
  std::vector<uint8_t> take() { return std::move(out_); }

 private:
  std::vector<uint8_t> out_;
};

/// std_msgs/Header: the first field of every stamped message.
struct WireHeader {
  uint32_t seq = 0;
  double stamp = 0;  // s
  std::string frame_id;
};
WireHeader read_header(WireReader& r);
void write_header(WireWriter& w, uint32_t seq, double stamp, const std::string& frame_id);

/// ROS time (sec, nsec) of a time in seconds (>= 0), rounded to the nanosecond.
void split_time(double seconds, uint32_t& sec, uint32_t& nsec);

}  // namespace storm::rosio
