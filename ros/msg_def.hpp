#pragma once
// ROS 1 message definitions without ROS: the text a bag's connection or a topic's header carries
// (the root type's .msg text, then each type it uses after a line of 80 '=' and "MSG: pkg/Type"),
// parsed into fields, and the MD5 sum that ROS derives from it (genmsg's rule: constants, then
// fields, each nested type replaced by its own sum). A Livox CustomMsg is read from the definition
// its bag carries, with no compiled Livox package; our own types' definitions are shipped in
// ros/msg/ and embedded here.
#include <map>
#include <string>
#include <vector>

namespace storm::rosio {

struct MsgField {
  std::string type;  // full name for messages ("std_msgs/Header"), else the builtin ("float32", "time")
  std::string name;
  int array = kNotArray;  // kNotArray, kVariable, or the fixed length
  static constexpr int kNotArray = -2, kVariable = -1;
  [[nodiscard]] bool builtin() const;
};

struct MsgSpec {
  std::string type;  // "pkg/Name"
  std::string text;  // the .msg text as given
  std::vector<MsgField> fields;
  std::vector<std::string> constants;  // "type name=value", in order
};

/// Bytes of a fixed-size builtin (bool, int8 .. float64, time, duration); 0 for string or unknown.
size_t builtin_size(const std::string& type);

class MsgDefinitions {
 public:
  /// A connection's full definition of `datatype`. Throws WireError naming the line that does not parse.
  static MsgDefinitions parse(const std::string& datatype, const std::string& definition);
  /// Our shipped types (ros/msg/): "storm_sil/Truth", "livox_ros_driver2/CustomMsg", ...
  static const MsgDefinitions& shipped(const std::string& datatype);

  [[nodiscard]] const MsgSpec& root() const { return specs_.at(root_); }
  /// The spec of a type the definition holds; throws WireError when it does not.
  [[nodiscard]] const MsgSpec& spec(const std::string& type) const;
  /// genmsg's MD5 sum of a type, as 32 hex digits.
  [[nodiscard]] std::string md5(const std::string& type) const;
  [[nodiscard]] std::string md5() const { return md5(root_); }
  /// The full definition, as a connection header carries it (root first).
  [[nodiscard]] std::string full_text() const;
  /// Bytes of one element of `type` when every field has a fixed size (0 otherwise), and the byte
  /// offset of each of its fields by name.
  [[nodiscard]] size_t fixed_size(const std::string& type, std::map<std::string, std::pair<size_t, std::string>>* offsets = nullptr) const;

 private:
  std::string root_;
  std::vector<std::string> order_;  // types in the order they appear in the text
  std::map<std::string, MsgSpec> specs_;
};

}  // namespace storm::rosio
