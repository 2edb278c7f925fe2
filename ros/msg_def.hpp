#pragma once
// ROS 1 message definitions without ROS: the text a bag's connection or a topic's header carries
// (the root type's .msg text, then each type it uses after a line of 80 '=' and "MSG: pkg/Type"),
// parsed into fields, and the MD5 sum that ROS derives from it (genmsg's rule: constants, then
// fields, each nested type replaced by its own sum). A Livox CustomMsg is read from the definition
// its bag carries, with no compiled Livox package; our own types' definitions are shipped in
// ros/msg/ and embedded here.
#include <functional>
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

/// The .msg text of a type in ros/msg/ (ROS 1), nullptr when there is none.
const char* shipped_text(const std::string& type);

/// Bytes of a fixed-size builtin (bool, int8 .. float64, time, duration); 0 for string or unknown.
size_t builtin_size(const std::string& type);

class MsgDefinitions {
 public:
  /// A connection's full definition of `datatype`. Throws WireError naming the line that does not parse.
  static MsgDefinitions parse(const std::string& datatype, const std::string& definition);
  /// Our shipped types (ros/msg/): "storm_sil/Truth", "livox_ros_driver2/CustomMsg", ...
  static const MsgDefinitions& shipped(const std::string& datatype);
  /// The full definition of `datatype` from each type's own .msg text (`text_of` throws WireError
  /// for a type it does not know): the root's text, then each type it uses, depth first, once each.
  static MsgDefinitions assemble(const std::string& datatype, const std::function<std::string(const std::string&)>& text_of);

  [[nodiscard]] const MsgSpec& root() const { return specs_.at(root_); }
  /// Every type the definition holds, in the order of its text (root first).
  [[nodiscard]] const std::vector<std::string>& types() const { return order_; }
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
