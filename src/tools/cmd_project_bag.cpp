// dpn project-bag: the depth front end over a recorded bag, offline. Reads the depth images, camera infos,
// tf and pan/tilt joint states a robot (or `dpn simulate`) records, puts the head transforms the HeadTf
// nodelet would broadcast next to the recorded tf, and writes what DepthToPoints would publish:
// /obstacle_points and /view_footprint, one pair per depth frame, for `dpn world-model --frames`. Depth frames
// may be raw (sensor_msgs/Image) or compressedDepth (sensor_msgs/CompressedImage on <depth topic>/compressedDepth),
// decoded by the same code as the compressedDepth image_transport plugin.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/ros/compressed_depth_subscriber.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/head_transforms.hpp"
#include "command.hpp"
#include "projection_options.hpp"

namespace depth_polygon_nav::tools {
namespace {

const char* kUsage =
    R"(usage: dpn project-bag --bag IN.bag --out OUT.bag [--first N] [--h-min H] [--h-max H]
                       [--min-range R] [--max-range R] [--depth-topic T] [--info-topic T]
                       [--fixed-frame F] [--depth-transport raw|compressedDepth|auto]

Runs the depth front end (HeadTf + DepthToPoints) over a recorded bag offline and writes
/obstacle_points (PointCloud2, fixed frame) and /view_footprint for every depth frame whose camera pose
the recorded tf and joint states give. Prints how many frames were projected and dropped.
  --first N        only the first N depth frames (e.g. 6: the thesis's start-up sweep)
  --depth-topic    default /camera/depth/image_raw;  --info-topic  default /camera/depth/camera_info
  --fixed-frame    frame of the output (default odom)
  --depth-transport  raw: Images on the depth topic; compressedDepth: CompressedImages on
                   <depth topic>/compressedDepth; auto (default): raw if the bag has it, else compressedDepth
)";

// The topic the depth frames are read from, per --depth-transport.
std::string depthFramesTopic(const rosbag::Bag& bag, const std::string& depth_topic, const std::string& transport) {
  const std::string compressed = depth_topic + "/compressedDepth";
  if (transport == "raw") return depth_topic;
  if (transport == "compressedDepth") return compressed;
  if (transport != "auto") throw UsageError("--depth-transport must be raw, compressedDepth or auto");
  rosbag::View raw(bag, rosbag::TopicQuery(depth_topic));
  return raw.size() > 0 ? depth_topic : compressed;
}

int runProjectBag(const Args& args) {
  std::set<std::string> known{"bag", "out", "first", "depth-topic", "info-topic", "fixed-frame", "depth-transport"};
  known.insert(projectionOptions().begin(), projectionOptions().end());
  args.allowOnly(known);
  const std::string in_path = args.str("bag"), out_path = args.str("out");
  const std::string depth_topic = args.str("depth-topic", "/camera/depth/image_raw");
  const std::string info_topic = args.str("info-topic", "/camera/depth/camera_info");
  const std::string world = args.str("fixed-frame", "odom");
  const std::string transport = args.str("depth-transport", "auto");
  const int first = args.integer("first", 0);
  if (first < 0) throw UsageError("--first must be >= 0 (0: every frame)");
  const DepthProjectionParams params = projectionParams(args);
  if (!std::filesystem::exists(in_path)) throw UsageError("--bag: '" + in_path + "' does not exist");

  rosbag::Bag in;
  try {
    in.open(in_path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw io::FileError("cannot read bag '" + in_path + "': " + e.what());
  }
  // Pass 1: the whole tf history (recorded plus the head's), so any frame can be looked up at its stamp.
  rosbag::View all(in);
  tf2::BufferCore tf(ros::Duration(std::max(10.0, (all.getEndTime() - all.getBeginTime()).toSec() + 10.0)));
  const RobotGeometry geometry;
  const ros_conv::HeadFrames frames;
  for (const auto& t : ros_conv::headStaticTransforms(geometry, frames, all.getBeginTime()))
    tf.setTransform(t, "head", true);
  ros_conv::PanTilt joints;
  std::map<ros::Time, sensor_msgs::CameraInfo::ConstPtr> infos;
  for (const rosbag::MessageInstance& m :
       rosbag::View(in, rosbag::TopicQuery({"/tf", "/tf_static", "/joint_states", info_topic}))) {
    if (auto msg = m.instantiate<tf2_msgs::TFMessage>()) {
      for (const auto& t : msg->transforms) tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
    } else if (auto js = m.instantiate<sensor_msgs::JointState>()) {
      try {
        if (auto j = ros_conv::readPanTilt(*js, frames, joints)) {
          joints = *j;
          for (const auto& t : ros_conv::headJointTransforms(frames, joints, js->header.stamp))
            tf.setTransform(t, "head");
        }
      } catch (const std::invalid_argument&) {
        // a non-finite reading: the head keeps its last pose, as HeadTf does
      }
    } else if (auto info = m.instantiate<sensor_msgs::CameraInfo>()) {
      infos[info->header.stamp] = info;
    }
  }

  // Pass 2: project each depth frame at its stamp.
  rosbag::Bag out;
  const std::string tmp = out_path + ".tmp";
  out.open(tmp, rosbag::bagmode::Write);
  std::unique_ptr<DepthProjector> projector;
  ProjectionResult result;
  size_t projected = 0, no_info = 0, no_tf = 0, bad = 0, points = 0;
  const std::string frames_topic = depthFramesTopic(in, depth_topic, transport);
  for (const rosbag::MessageInstance& m : rosbag::View(in, rosbag::TopicQuery(frames_topic))) {
    if (first > 0 && projected >= static_cast<size_t>(first)) break;
    sensor_msgs::ImageConstPtr image = m.instantiate<sensor_msgs::Image>();
    if (!image) {
      const auto compressed = m.instantiate<sensor_msgs::CompressedImage>();
      if (!compressed) continue;
      try {
        image = ros_conv::fromCompressedDepth(*compressed);
      } catch (const InputError& e) {
        ++bad;
        std::cerr << "dpn project-bag: frame at " << compressed->header.stamp << " dropped: " << e.what() << "\n";
        continue;
      }
    }
    const auto info = infos.find(image->header.stamp);
    if (info == infos.end()) {
      ++no_info;
      continue;
    }
    geometry_msgs::TransformStamped pose;
    try {
      pose = tf.lookupTransform(world, image->header.frame_id, image->header.stamp);
    } catch (const tf2::TransformException&) {
      ++no_tf;
      continue;
    }
    try {
      const CameraModel camera = ros_conv::toCameraModel(*info->second);
      if (!projector || !projector->camera().sameIntrinsics(camera))
        projector = std::make_unique<DepthProjector>(camera, params);
      projector->project(ros_conv::toDepthView(*image), ros_conv::toEigen(pose.transform), result);
    } catch (const InputError& e) {
      ++bad;
      std::cerr << "dpn project-bag: frame at " << image->header.stamp << " dropped: " << e.what() << "\n";
      continue;
    }
    std_msgs::Header header;
    header.stamp = image->header.stamp;
    header.frame_id = world;
    out.write("/obstacle_points", header.stamp, ros_conv::toCloud(result.points, header));
    out.write("/view_footprint", header.stamp, ros_conv::toMsg(result.footprint, header));
    ++projected;
    points += result.points.size();
  }
  out.close();
  std::filesystem::rename(tmp, out_path);
  std::cout << "projected " << projected << " depth frames (" << points << " obstacle points) -> " << out_path;
  if (no_info + no_tf + bad > 0)
    std::cout << "; dropped " << no_info << " without camera_info, " << no_tf << " without a camera pose, " << bad
              << " invalid";
  std::cout << "\n";
  return projected > 0 ? 0 : 1;
}

}  // namespace

DPN_COMMAND("project-bag", "depth front end over a recorded bag -> obstacle points + footprints bag", kUsage,
            runProjectBag);

}  // namespace depth_polygon_nav::tools
