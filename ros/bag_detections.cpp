// Recorded detections from a bag (storm score --detections FILE.bag[:TOPIC]).
#include <algorithm>

#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "ros/bag_source.hpp"
#include "ros/msg_def.hpp"
#include "ros/storm_msgs.hpp"
#include "ros/wire.hpp"

namespace storm::rosio {

using harness::InputError;

std::shared_ptr<harness::RecordedDetections> read_detections_bag(const std::string& spec) {
  std::string file = spec, topic;
  if (const size_t colon = spec.find(".bag:"); colon != std::string::npos) {
    file = spec.substr(0, colon + 4);
    topic = spec.substr(colon + 5);
  }
  rosbag::Bag bag;
  auto rec = std::make_shared<harness::RecordedDetections>();
  rec->file = spec;
  try {
    bag.open(file, rosbag::bagmode::Read);
    rosbag::View all(bag);
    std::vector<std::string> candidates;
    std::string listing;
    for (const auto* c : all.getConnections()) {
      listing += fmt::format("  {} ({})", c->topic, c->datatype);
      if (c->datatype == kDetectionsType) candidates.push_back(c->topic);
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    if (topic.empty()) {
      if (candidates.size() != 1)
        throw InputError(fmt::format("{}: {} storm_sil/Detections topics; name one as {}:TOPIC. The bag has:{}", file,
                                     candidates.empty() ? "no" : std::to_string(candidates.size()), file,
                                     listing.empty() ? " nothing" : listing));
      topic = candidates.front();
    } else if (std::find(candidates.begin(), candidates.end(), topic) == candidates.end()) {
      throw InputError(fmt::format("{}: no storm_sil/Detections topic {}. The bag has:{}", file, topic, listing));
    }
    const std::string ours = MsgDefinitions::shipped(kDetectionsType).md5();
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      if (m.getMD5Sum() != ours)
        throw InputError(fmt::format("{}: topic {} is storm_sil/Detections of another definition (MD5 {}, ours {})", file,
                                     topic, m.getMD5Sum(), ours));
      std::vector<uint8_t> b(m.size());
      ros::serialization::OStream s(b.data(), static_cast<uint32_t>(b.size()));
      m.write(s);
      DetectionsMessage d;
      try {
        d = decode_detections(b.data(), b.size());
      } catch (const WireError& e) {
        throw InputError(fmt::format("{}: topic {}, message at {:.6f} s: {}", file, topic, m.getTime().toSec(), e.what()));
      }
      rec->rows += d.tracks.size();
      rec->frames.push_back({d.stamp, std::move(d.tracks)});
    }
  } catch (const rosbag::BagException& e) {
    throw InputError(fmt::format("{}: not a readable ROS 1 bag ({})", file, e.what()));
  }
  std::stable_sort(rec->frames.begin(), rec->frames.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  rec->used.assign(rec->frames.size(), false);
  return rec;
}

}  // namespace storm::rosio
