#include "ros/bag_source.hpp"

#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "ros/storm_msgs.hpp"
#include "ros/wire.hpp"

namespace storm::rosio {

namespace fs = std::filesystem;
using harness::InputError;

namespace {

class RosbagCursor final : public MessageCursor {
 public:
  RosbagCursor(const MessageStore& s, const std::vector<std::unique_ptr<rosbag::Bag>>& bags,
               const std::vector<std::string>& topics)
      : s_(s) {
    for (const auto& bag : bags) view_.addQuery(*bag, rosbag::TopicQuery(topics));
    it_ = view_.begin();
  }
  bool next(StoreMessage& m) override {
    try {
      if (it_ == view_.end()) return false;
      const rosbag::MessageInstance& x = *it_;
      m.topic = &s_.topics().at(x.getTopic());
      m.time = x.getTime().toSec();
      m.bytes.resize(x.size());
      ros::serialization::OStream out(m.bytes.data(), static_cast<uint32_t>(m.bytes.size()));
      x.write(out);
      ++it_;
      return true;
    } catch (const rosbag::BagException& e) {
      throw harness::InputError(fmt::format("{}: the bag does not read on ({})", s_.name(), e.what()));
    }
  }

 private:
  const MessageStore& s_;
  rosbag::View view_;
  rosbag::View::iterator it_;
};

class RosbagStore final : public MessageStore {
 public:
  explicit RosbagStore(const std::vector<fs::path>& files);
  [[nodiscard]] std::string name() const override {
    return files_.size() == 1 ? files_.front().string()
                              : fmt::format("{} .. {} ({} bags)", files_.front().string(), files_.back().string(), files_.size());
  }
  [[nodiscard]] std::string holder() const override {
    return files_.size() == 1 ? "one bag" : fmt::format("{} bags", files_.size());
  }
  [[nodiscard]] std::string file_of(double t) const override {
    for (size_t i = 0; i < files_.size(); ++i)
      if (t >= spans_[i].first && t <= spans_[i].second) return files_[i].string();
    return files_.front().string();
  }
  [[nodiscard]] std::unique_ptr<MessageCursor> read(const std::vector<std::string>& topics) const override {
    return std::make_unique<RosbagCursor>(*this, bags_, topics);
  }

 private:
  std::vector<fs::path> files_;
  std::vector<std::unique_ptr<rosbag::Bag>> bags_;
  std::vector<std::pair<double, double>> spans_;  // bag time of each file's first and last message
};

RosbagStore::RosbagStore(const std::vector<fs::path>& files) : files_(files) {
  for (const auto& f : files) {
    auto bag = std::make_unique<rosbag::Bag>();
    try {
      bag->open(f.string(), rosbag::bagmode::Read);
      rosbag::View all(*bag);
      for (const auto* c : all.getConnections()) {
        const auto [it, fresh] = topics_.emplace(c->topic, StoreTopic{});
        StoreTopic& t = it->second;
        if (!fresh && t.type != c->datatype)
          throw InputError(fmt::format("{}: topic {} carries both {} and {}", f.string(), c->topic, t.type, c->datatype));
        if (!fresh) continue;
        t.name = c->topic, t.type = c->datatype, t.md5 = c->md5sum;
        if (t.type == kLivoxCustomType) t.defs = std::make_shared<MsgDefinitions>(MsgDefinitions::parse(c->datatype, c->msg_def));
      }
      spans_.emplace_back(all.size() ? all.getBeginTime().toSec() : 0, all.size() ? all.getEndTime().toSec() : 0);
    } catch (const rosbag::BagException& e) {
      const std::string why = e.what();
      const bool cut = why.find("reading from file") != std::string::npos || why.find("ndex") != std::string::npos;
      throw InputError(fmt::format("{}: not a readable ROS 1 bag ({}){}", f.string(), why,
                                   cut ? "; it looks cut short or still being recorded: `rosbag reindex` may recover it"
                                       : ""));
    } catch (const WireError& e) {
      throw InputError(fmt::format("{}: {}", f.string(), e.what()));
    }
    bags_.push_back(std::move(bag));
  }
  for (auto& [name, t] : topics_) {
    rosbag::View v;
    for (const auto& bag : bags_) v.addQuery(*bag, rosbag::TopicQuery(name));
    t.count = v.size();
    if (t.count) t.first = v.getBeginTime().toSec(), t.last = v.getEndTime().toSec();
  }
}

}  // namespace

std::unique_ptr<harness::FrameSource> bag_source(const std::vector<fs::path>& files, const BagOptions& o,
                                                 harness::SourceInfo& info, std::string& summary) {
  const std::string label = files.size() == 1 ? files.front().stem().string() : files.front().parent_path().filename().string();
  try {
    return recording_source(std::make_unique<RosbagStore>(files), label, o, info, summary);
  } catch (const rosbag::BagException& e) {
    throw InputError(fmt::format("{}: the bag does not read ({})", files.front().string(), e.what()));
  }
}

}  // namespace storm::rosio
