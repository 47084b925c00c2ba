// The ROS side of the Kinect driver over libfreenect (nodelet depth_polygon_nav/FreenectDriver), as a class
// gtest can construct. Debian ships libfreenect but no ROS driver for it.
//   publishes   depth/image_raw (16UC1 mm, 0 = no return, 640x480 at 30 Hz) + depth/camera_info
//               (image_transport camera publisher), both in ~frame_id;
//               joint_states (sensor_msgs/JointState: the tilt motor as ~tilt_joint, rad, positive = up);
//               imu (sensor_msgs/Imu: linear_acceleration only, in ~imu_frame_id, in the accelerometer's
//               axes as libfreenect reports them; orientation and angular velocity covariance[0] = -1)
//   subscribes  tilt_angle (std_msgs/Float64, rad, REP-103: positive = up; clamped to the motor's +-31 deg)
//   services    depth/set_camera_info (camera_info_manager)
//   parameters  ~device_index (0), ~frame_id (camera_depth_optical_frame), ~imu_frame_id (camera_link),
//               ~tilt_joint (camera_tilt_joint), ~camera_name (kinect_depth), ~camera_info_url ("": the
//               Kinect intrinsics of CameraModel::kinect()), ~depth_mode (auto | mm | disparity),
//               ~state_rate (Hz of joint_states and imu, 10), ~frame_timeout (s without a frame before the
//               device is reopened, 2), ~reconnect_interval (s between attempts to open it, 1),
//               ~expected_rate (30, diagnostics)
// Depth: with depth_mode auto, libfreenect's millimetre mode when the library offers it and has registration
// data (a real device, or a fakenect recording with device.json); otherwise raw 11-bit disparity converted
// with the published Kinect model (perception/kinect_disparity.hpp). The device runs on the driver's own
// thread (freenect_process_events), never on a manager thread; a device that fails or sends nothing for
// ~frame_timeout is closed and reopened every ~reconnect_interval, so the driver survives an unplug.
#pragma once

#include <camera_info_manager/camera_info_manager.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/perception/kinect_disparity.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"

struct _freenect_context;
struct _freenect_device;

namespace depth_polygon_nav {

struct FreenectDriverParams {
  enum class DepthMode { kAuto, kMillimetres, kDisparity };
  int device_index = 0;
  std::string frame_id = "camera_depth_optical_frame";
  std::string imu_frame_id = "camera_link";
  std::string tilt_joint = "camera_tilt_joint";
  std::string camera_name = "kinect_depth";
  std::string camera_info_url;
  DepthMode depth_mode = DepthMode::kAuto;
  double state_rate = 10.0;
  double frame_timeout = 2.0;
  double reconnect_interval = 1.0;

  static FreenectDriverParams from(const ParameterSource& source);
  void validate() const;  ///< throws ParameterError naming the parameter
};

class FreenectDriverRos {
 public:
  FreenectDriverRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~FreenectDriverRos();
  FreenectDriverRos(const FreenectDriverRos&) = delete;
  FreenectDriverRos& operator=(const FreenectDriverRos&) = delete;

  bool connected() const { return connected_; }
  /// Whether frames arrive as 11-bit disparity converted here (false: libfreenect's millimetre mode).
  bool convertsDisparity() const { return converts_disparity_; }
  const StageDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  static void depthCallback(_freenect_device* dev, void* depth, uint32_t timestamp);

  void run();  ///< the device thread
  bool open();
  void close();
  void onDepth(const void* depth);  ///< one frame of 16-bit values, in a buffer of any alignment
  void publishState();
  void onTiltCommand(const std_msgs::Float64ConstPtr& msg);

  ros::NodeHandle nh_, pnh_;
  std::string name_;
  FreenectDriverParams params_;
  StageDiagnostics diagnostics_;
  KinectDisparity disparity_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::CameraPublisher depth_pub_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> info_manager_;
  ros::Publisher joint_pub_, imu_pub_;
  ros::Subscriber tilt_sub_;

  _freenect_context* ctx_ = nullptr;
  _freenect_device* dev_ = nullptr;
  std::thread thread_;
  std::atomic<bool> running_{false}, connected_{false}, converts_disparity_{false};
  std::mutex tilt_mutex_;
  std::optional<double> tilt_command_;  ///< degrees, taken by the device thread
  std::vector<uint16_t> mm_;            ///< conversion buffer, device thread only
  ros::WallTime last_frame_, last_state_;
  uint64_t frames_ = 0, reconnects_ = 0;
  std::string device_state_ = "not opened";
  mutable std::mutex state_mutex_;  // guards device_state_ and the counters for the diagnostics
};

}  // namespace depth_polygon_nav
