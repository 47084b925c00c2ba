#include "depth_polygon_nav/ros/fusion_bag.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>

#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/grid_conversions.hpp"

namespace depth_polygon_nav::ros_conv {

namespace {

/// Pan/tilt readings over time, interpolated linearly between the two around a stamp.
class JointTrack {
 public:
  void add(double t, double pan, double tilt) { samples_[t] = {pan, tilt}; }
  bool at(double t, double max_gap, double& pan, double& tilt) const {
    auto hi = samples_.lower_bound(t);
    if (hi == samples_.end()) return false;
    if (hi->first == t) {
      pan = hi->second.first;
      tilt = hi->second.second;
      return true;
    }
    if (hi == samples_.begin()) return false;
    auto lo = std::prev(hi);
    if (hi->first - lo->first > max_gap) return false;
    const double u = (t - lo->first) / (hi->first - lo->first);
    pan = lo->second.first + u * (hi->second.first - lo->second.first);
    tilt = lo->second.second + u * (hi->second.second - lo->second.second);
    return true;
  }

 private:
  std::map<double, std::pair<double, double>> samples_;
};

struct Poses {
  std::unique_ptr<tf2::BufferCore> tf;
  JointTrack joints;
  std::unique_ptr<sensor_msgs::CameraInfo> camera_info;
};

/// First pass: every transform, joint state and the camera's intrinsics.
Poses readPoses(rosbag::Bag& bag, const FusionBagOptions& o) {
  rosbag::View all(bag);
  Poses p;
  const ros::Duration span = all.getEndTime() - all.getBeginTime();
  p.tf = std::make_unique<tf2::BufferCore>(span + ros::Duration(10.0));
  // HeadTf's static base_footprint -> base_link, so that the laser (on base_link) is found.
  geometry_msgs::TransformStamped base = tf2::eigenToTransform(o.geometry.baseFootprintToBaseLink());
  base.header.frame_id = o.footprint_frame;
  base.child_frame_id = o.base_frame;
  p.tf->setTransform(base, "geometry", true);
  for (const rosbag::MessageInstance& m : all) {
    if (m.getTopic() == "/tf" || m.getTopic() == "/tf_static") {
      const bool fixed = m.getTopic() == "/tf_static";
      if (auto tf = m.instantiate<tf2_msgs::TFMessage>())
        for (const auto& t : tf->transforms) p.tf->setTransform(t, "bag", fixed);
    } else if (m.getTopic() == o.joint_states_topic) {
      auto js = m.instantiate<sensor_msgs::JointState>();
      if (!js) continue;
      double pan = 0, tilt = 0;
      int found = 0;
      for (size_t i = 0; i < js->name.size() && i < js->position.size(); ++i) {
        if (js->name[i] == o.pan_joint) {
          pan = js->position[i];
          found |= 1;
        } else if (js->name[i] == o.tilt_joint) {
          tilt = js->position[i];
          found |= 2;
        }
      }
      if (found == 3) p.joints.add(js->header.stamp.toSec(), pan, tilt);
    } else if (m.getTopic() == o.camera_info_topic && !p.camera_info) {
      if (auto info = m.instantiate<sensor_msgs::CameraInfo>())
        p.camera_info = std::make_unique<sensor_msgs::CameraInfo>(*info);
    }
  }
  return p;
}

}  // namespace

FusionBagSummary fuseBag(const std::string& path, const FusionBagOptions& options, GridFusion& fusion,
                         const std::function<void(const FusedScan&)>& on_scan) {
  options.geometry.validate();
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  Poses poses = readPoses(bag, options);
  std::unique_ptr<DepthProjector> projector;
  if (poses.camera_info)
    projector = std::make_unique<DepthProjector>(toCameraModel(*poses.camera_info), options.projection);

  FusionBagSummary summary;
  ProjectionResult projected;
  using Clock = std::chrono::steady_clock;
  auto timed = [&](auto&& f) {
    const auto t0 = Clock::now();
    f();
    summary.update_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  };
  rosbag::View sensors(bag, rosbag::TopicQuery(std::vector<std::string>{options.scan_topic, options.depth_topic}));
  for (const rosbag::MessageInstance& m : sensors) {
    if (m.getTopic() == options.depth_topic) {
      auto image = m.instantiate<sensor_msgs::Image>();
      if (!image) continue;
      ++summary.depth_frames;
      double pan, tilt;
      geometry_msgs::TransformStamped world_footprint;
      try {
        world_footprint = poses.tf->lookupTransform(options.fixed_frame, options.footprint_frame, image->header.stamp);
      } catch (const tf2::TransformException&) {
        ++summary.dropped_depth;
        continue;
      }
      if (!projector || !poses.joints.at(image->header.stamp.toSec(), options.max_joint_gap, pan, tilt)) {
        ++summary.dropped_depth;
        continue;
      }
      const Eigen::Isometry3d world_T_optical =
          toEigen(world_footprint.transform) * options.geometry.opticalInFootprint(pan, tilt);
      try {
        projector->project(toDepthView(*image), world_T_optical, projected);
      } catch (const InputError&) {  // an encoding or size the camera_info does not describe
        ++summary.dropped_depth;
        continue;
      }
      timed([&] { fusion.addKinect(projected.points, projected.footprint); });
    } else {
      auto msg = m.instantiate<sensor_msgs::LaserScan>();
      if (!msg) continue;
      ++summary.scans;
      summary.laser_frame = msg->header.frame_id;
      geometry_msgs::TransformStamped pose;
      try {
        pose = poses.tf->lookupTransform(options.fixed_frame, msg->header.frame_id, msg->header.stamp);
      } catch (const tf2::TransformException&) {
        ++summary.dropped_scans;
        continue;
      }
      FusedScan fused;
      fused.stamp = msg->header.stamp.toSec();
      fused.laser = toScanPose(toEigen(pose.transform));
      fused.real = fromMsg(*msg);
      fused.virtual_scan = options.virtual_scan.geometryFor(fused.real);
      timed([&] {
        fusion.addScan(fused.real, fused.laser);
        fusion.fuse();
        fusion.virtualScan(fused.laser, fused.virtual_scan);
      });
      if (on_scan) on_scan(fused);
    }
  }
  return summary;
}

}  // namespace depth_polygon_nav::ros_conv
