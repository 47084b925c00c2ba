#include "depth_polygon_nav/sim_ros/sim_bag.hpp"

#include <ros/message_traits.h>
#include <rosbag/bag.h>

#include <boost/make_shared.hpp>
#include <cstdio>
#include <cstring>

#include "depth_polygon_nav/ros/compressed_depth_subscriber.hpp"

namespace depth_polygon_nav::ros_conv {

namespace {
rosbag::CompressionType compressionFrom(const std::string& name) {
  if (name == "none") return rosbag::compression::Uncompressed;
  if (name == "lz4") return rosbag::compression::LZ4;
  if (name == "bz2") return rosbag::compression::BZ2;
  throw InputError("compression '" + name + "' is not none, lz4 or bz2");
}

/// A latched connection, so that `rosbag play` latches /tf_static as a live static broadcaster does.
template <class M>
boost::shared_ptr<ros::M_string> latchedConnection(const M& msg) {
  auto h = boost::make_shared<ros::M_string>();
  (*h)["type"] = ros::message_traits::datatype(msg);
  (*h)["md5sum"] = ros::message_traits::md5sum(msg);
  (*h)["message_definition"] = ros::message_traits::definition(msg);
  (*h)["callerid"] = "/dpn_simulate";
  (*h)["latching"] = "1";
  return h;
}
/// Every scheduled message of the run, in time order.
void recordRun(rosbag::Bag& bag, sim::Simulator& sim, const sim::Script& script, SimMessageFactory& factory,
               const SimBagOptions& options, SimBagSummary& summary) {
  auto stampOf = [&](double t) { return ros::Time(script.start_time + t); };
  auto record = [&](const std::string& topic, double t, const auto& msg, bool latched = false) {
    if (latched)
      bag.write(topic, stampOf(t), msg, latchedConnection(msg));
    else
      bag.write(topic, stampOf(t), msg);
    ++summary.messages[topic];
  };

  record(SimTopics::kTfStatic, 0.0, factory.staticTransforms(sim, stampOf(0.0)), true);
  sim::SensorSchedule schedule = sim::scriptSchedule(script);
  summary.begin = script.start_time;
  sensor_msgs::Image image;
  sensor_msgs::CameraInfo info;
  std::vector<uint16_t> mm;
  while (!schedule.empty()) {
    const sim::SensorEvent e = schedule.pop();
    sim::runScript(script, sim, e.time);
    const ros::Time stamp = stampOf(e.time);
    switch (e.stream) {
      case sim::Stream::kPose:
        record(SimTopics::kTf, e.time, factory.pose(sim, stamp));
        if (sim.inCollision()) ++summary.collisions;
        break;
      case sim::Stream::kJointStates:
        record(SimTopics::kJointStates, e.time, factory.joints(sim, stamp));
        break;
      case sim::Stream::kScan:
        record(SimTopics::kScan, e.time, factory.scan(sim, stamp, 1.0 / script.rates.scan));
        break;
      case sim::Stream::kDepth:
        factory.depth(sim, stamp, image, info);
        if (options.depth_format == "compressedDepth") {
          CompressedDepthOptions lossless;
          lossless.depth_max = 65.535;  // every 16-bit value is kept (a recorder's default drops beyond 10 m)
          record(std::string(SimTopics::kDepth) + "/compressedDepth", e.time, toCompressedDepth(image, lossless));
        } else {
          record(SimTopics::kDepth, e.time, image);
        }
        record(SimTopics::kCameraInfo, e.time, info);
        if (options.on_depth) {
          mm.resize(image.data.size() / 2);
          std::memcpy(mm.data(), image.data.data(), mm.size() * 2);
          options.on_depth(stamp.toSec(), sim, mm);
        }
        break;
      case sim::Stream::kClock:
        break;
    }
    summary.end = stamp.toSec();
  }
}

}  // namespace

SimBagSummary writeSimulationBag(const sim::Scene& scene, const sim::Script& script, sim::SimulatorConfig config,
                                 const std::string& path, const SimBagOptions& options) {
  script.validate();
  const rosbag::CompressionType compression = compressionFrom(options.compression);
  if (options.depth_format != "raw" && options.depth_format != "compressedDepth")
    throw InputError("depth format '" + options.depth_format + "' is not raw or compressedDepth");
  config.robot.drive = script.drive;
  sim::Simulator sim(scene, config, script.start, script.start_pan, script.start_tilt);
  SimMessageFactory factory(options.frames);
  SimBagSummary summary;

  // Written under a temporary name and renamed at the end, so a failed run leaves no half bag behind.
  const std::string partial = path + ".partial";
  rosbag::Bag bag;
  bag.open(partial, rosbag::bagmode::Write);
  bag.setCompression(compression);
  try {
    recordRun(bag, sim, script, factory, options, summary);
  } catch (...) {
    bag.close();
    std::remove(partial.c_str());
    throw;
  }
  bag.close();
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
  }
  return summary;
}

}  // namespace depth_polygon_nav::ros_conv
