#include "bag.hpp"

#include <boost/filesystem.hpp>
#include <set>

namespace graspflow::ros_bridge {

BagWriter::BagWriter(std::string path, const std::string& compression) : path_(std::move(path)) {
  const std::string active = path_ + ".active";
  try {
    bag_.open(active, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot write the bag '" + active + "': " + e.what());
  }
  bag_.setCompression(compression == "lz4"   ? rosbag::compression::LZ4
                      : compression == "bz2" ? rosbag::compression::BZ2
                                             : rosbag::compression::Uncompressed);
}

BagWriter::~BagWriter() {
  try {
    bag_.close();
    boost::filesystem::rename(path_ + ".active", path_);
  } catch (const std::exception&) {
    // Nothing to throw to at the end of a run; FILE.active is left for `rosbag reindex`.
  }
}

ros::Time BagWriter::bag_time(Timestamp ts) {
  return ts < 1 ? ros::Time(0, 1) : rosconv::to_ros_time(ts);
}

Contract BagWriterResource::describe() {
  Contract c("A rosbag being written by the run's recorders (the loader adds it for `run --record FILE.bag`)");
  c.provides<BagWriter>();
  c.param<std::string>("path", "", "the bag file; written as FILE.active and renamed when the run ends");
  c.param<std::string>("compression", "lz4", "chunk compression").one_of({"none", "lz4", "bz2"});
  return c;
}

std::shared_ptr<BagWriter> BagWriterResource::create(ResourceContext& ctx) {
  const std::string path = ctx.params().get<std::string>("path");
  if (path.empty()) throw std::runtime_error("parameter 'path' is empty");
  return std::make_shared<BagWriter>(path, ctx.params().get<std::string>("compression"));
}

BagTopic::BagTopic(const std::string& path, const std::string& topic, const std::string& datatype) {
  try {
    bag_.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot read the bag '" + path + "': " + e.what());
  }
  view_ = std::make_unique<rosbag::View>(bag_, rosbag::TopicQuery(topic));
  if (view_->size() == 0) {
    rosbag::View all(bag_);
    std::set<std::string> topics;
    for (const auto* c : all.getConnections()) topics.insert(c->topic);
    std::string list;
    for (const auto& t : topics) list += (list.empty() ? "" : ", ") + t;
    throw std::runtime_error("the bag '" + path + "' has no topic '" + topic + "' (it has: " + (list.empty() ? "none" : list) + ")");
  }
  for (const auto* c : view_->getConnections())
    if (c->datatype != datatype)
      throw std::runtime_error("the bag '" + path + "' has topic '" + topic + "' as " + c->datatype + ", not " + datatype);
  it_ = view_->begin();
}

std::vector<NodeType> bag_types() {
  std::vector<NodeType> out;
  for_each_travelling_type([&](auto kind, const std::string& name) {
    using T = typename decltype(kind)::type;
    out.push_back(GRASPFLOW_NODE(Record<T>, "ros_record_" + name));
    out.push_back(GRASPFLOW_NODE(Replay<T>, "ros_replay_" + name));
  });
  return out;
}

}  // namespace graspflow::ros_bridge
