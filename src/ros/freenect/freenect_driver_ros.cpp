#include "depth_polygon_nav/ros/freenect/freenect_driver_ros.hpp"

#include <libfreenect.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"

namespace depth_polygon_nav {

namespace {
constexpr double kMaxTiltDegrees = 31.0;  // the motor's range
constexpr double kDegrees = 180.0 / M_PI;

FreenectDriverParams::DepthMode depthModeFrom(const std::string& name) {
  if (name == "auto") return FreenectDriverParams::DepthMode::kAuto;
  if (name == "mm") return FreenectDriverParams::DepthMode::kMillimetres;
  if (name == "disparity") return FreenectDriverParams::DepthMode::kDisparity;
  throw ParameterError("depth_mode must be auto, mm or disparity, got '" + name + "'");
}

/// Registration data (what libfreenect's millimetre mode needs) exists for a real device, and for a fakenect
/// recording only when it holds device.json.
bool hasRegistration() {
  const char* fake = std::getenv("FAKENECT_PATH");
  return !fake || std::filesystem::exists(std::filesystem::path(fake) / "device.json");
}

std::optional<freenect_frame_mode> millimetreMode() {
  for (int i = 0; i < freenect_get_depth_mode_count(); ++i) {
    const freenect_frame_mode m = freenect_get_depth_mode(i);
    if (m.is_valid && m.resolution == FREENECT_RESOLUTION_MEDIUM && m.depth_format == FREENECT_DEPTH_MM) return m;
  }
  return std::nullopt;
}
}  // namespace

FreenectDriverParams FreenectDriverParams::from(const ParameterSource& source) {
  FreenectDriverParams p;
  p.device_index = source.get("device_index", p.device_index);
  p.frame_id = source.get("frame_id", p.frame_id);
  p.imu_frame_id = source.get("imu_frame_id", p.imu_frame_id);
  p.tilt_joint = source.get("tilt_joint", p.tilt_joint);
  p.camera_name = source.get("camera_name", p.camera_name);
  p.camera_info_url = source.get("camera_info_url", p.camera_info_url);
  p.depth_mode = depthModeFrom(source.get("depth_mode", "auto"));
  p.state_rate = source.get("state_rate", p.state_rate);
  p.frame_timeout = source.get("frame_timeout", p.frame_timeout);
  p.reconnect_interval = source.get("reconnect_interval", p.reconnect_interval);
  p.validate();
  return p;
}

void FreenectDriverParams::validate() const {
  if (device_index < 0) throw ParameterError("device_index must be >= 0, got " + std::to_string(device_index));
  if (frame_id.empty()) throw ParameterError("frame_id must not be empty");
  if (imu_frame_id.empty()) throw ParameterError("imu_frame_id must not be empty");
  if (tilt_joint.empty()) throw ParameterError("tilt_joint must not be empty");
  if (!(state_rate > 0 && state_rate <= 100))
    throw ParameterError("state_rate must be in (0, 100] Hz, got " + std::to_string(state_rate));
  if (!(frame_timeout > 0)) throw ParameterError("frame_timeout must be > 0 s, got " + std::to_string(frame_timeout));
  if (!(reconnect_interval > 0))
    throw ParameterError("reconnect_interval must be > 0 s, got " + std::to_string(reconnect_interval));
}

FreenectDriverRos::FreenectDriverRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 30.0)) {
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    status.add("device", device_state_);
    status.add("connected", connected_.load());
    status.add("depth",
               converts_disparity_ ? "11-bit disparity, converted with the Kinect model" : "libfreenect millimetres");
    status.add("frames", frames_);
    status.add("reconnects", reconnects_);
  });
  try {
    params_ = FreenectDriverParams::from(RosParameterSource(pnh_));
  } catch (const ParameterError& e) {
    ROS_ERROR_STREAM(name_ << ": bad parameter (" << e.what() << "); the driver does not start");
    diagnostics_.setConfigError(e.what());
    return;
  }

  ros::NodeHandle depth_nh(nh_, "depth");
  info_manager_ = std::make_unique<camera_info_manager::CameraInfoManager>(depth_nh, params_.camera_name);
  if (params_.camera_info_url.empty()) {
    info_manager_->setCameraInfo(ros_conv::toCameraInfo(CameraModel::kinect(), params_.frame_id, ros::Time()));
  } else if (!info_manager_->validateURL(params_.camera_info_url) ||
             !info_manager_->loadCameraInfo(params_.camera_info_url)) {
    const std::string why = "camera_info_url '" + params_.camera_info_url + "' cannot be loaded";
    ROS_ERROR_STREAM(name_ << ": bad parameter (" << why << "); the driver does not start");
    diagnostics_.setConfigError(why);
    return;
  }

  it_ = std::make_unique<image_transport::ImageTransport>(nh_);
  depth_pub_ = it_->advertiseCamera("depth/image_raw", 2);
  joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 5);
  imu_pub_ = nh_.advertise<sensor_msgs::Imu>("imu", 5);
  tilt_sub_ = nh_.subscribe("tilt_angle", 1, &FreenectDriverRos::onTiltCommand, this);
  running_ = true;
  thread_ = std::thread(&FreenectDriverRos::run, this);
}

FreenectDriverRos::~FreenectDriverRos() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void FreenectDriverRos::onTiltCommand(const std_msgs::Float64ConstPtr& msg) {
  if (!std::isfinite(msg->data)) {
    ROS_WARN_STREAM_THROTTLE(5.0, name_ << ": ignoring a non-finite tilt command");
    return;
  }
  std::lock_guard<std::mutex> lock(tilt_mutex_);
  tilt_command_ = std::clamp(msg->data * kDegrees, -kMaxTiltDegrees, kMaxTiltDegrees);
}

void FreenectDriverRos::run() {
  ros::WallTime next_attempt;
  auto setDeviceState = [this](const std::string& s) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (s != device_state_) ROS_INFO_STREAM(name_ << ": " << s);
    device_state_ = s;
  };
  while (running_) {
    const ros::WallTime now = ros::WallTime::now();
    if (!dev_) {
      if (now < next_attempt) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      next_attempt = now + ros::WallDuration(params_.reconnect_interval);
      if (!open()) continue;
    }
    timeval timeout{0, 100000};
    if (freenect_process_events_timeout(ctx_, &timeout) < 0) {
      setDeviceState("lost the device (libfreenect event error); reopening");
      close();
      continue;
    }
    if ((ros::WallTime::now() - last_frame_).toSec() > params_.frame_timeout) {
      setDeviceState("no frame for " + std::to_string(params_.frame_timeout) + " s; reopening");
      close();
      continue;
    }
    std::optional<double> tilt;
    {
      std::lock_guard<std::mutex> lock(tilt_mutex_);
      tilt.swap(tilt_command_);
    }
    if (tilt) freenect_set_tilt_degs(dev_, *tilt);
    if ((ros::WallTime::now() - last_state_).toSec() >= 1.0 / params_.state_rate) publishState();
  }
  close();
}

bool FreenectDriverRos::open() {
  auto fail = [this](const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      if (why != device_state_)
        ROS_WARN_STREAM(name_ << ": " << why << "; retrying every " << params_.reconnect_interval << " s");
      device_state_ = why;
    }
    close();
    return false;
  };
  if (freenect_init(&ctx_, nullptr) < 0) {
    ctx_ = nullptr;
    return fail("libfreenect cannot start (USB)");
  }
  freenect_set_log_level(ctx_, FREENECT_LOG_WARNING);
  freenect_select_subdevices(ctx_, static_cast<freenect_device_flags>(FREENECT_DEVICE_MOTOR | FREENECT_DEVICE_CAMERA));
  const int count = freenect_num_devices(ctx_);
  if (count <= params_.device_index)
    return fail("no Kinect at device_index " + std::to_string(params_.device_index) + " (" +
                std::to_string(std::max(count, 0)) + " found)");
  if (freenect_open_device(ctx_, &dev_, params_.device_index) < 0) {
    dev_ = nullptr;
    return fail("cannot open Kinect " + std::to_string(params_.device_index));
  }

  const std::optional<freenect_frame_mode> mm = millimetreMode();
  bool use_mm = false;
  switch (params_.depth_mode) {
    case FreenectDriverParams::DepthMode::kAuto:
      use_mm = mm && hasRegistration();
      break;
    case FreenectDriverParams::DepthMode::kMillimetres:
      if (!mm || !hasRegistration()) return fail("depth_mode mm: no millimetre mode or no registration data");
      use_mm = true;
      break;
    case FreenectDriverParams::DepthMode::kDisparity:
      break;
  }
  const freenect_frame_mode mode =
      use_mm ? *mm : freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT);
  converts_disparity_ = !use_mm;
  mm_.assign(static_cast<size_t>(mode.width) * static_cast<size_t>(mode.height), 0);
  freenect_set_user(dev_, this);
  freenect_set_depth_callback(dev_, &FreenectDriverRos::depthCallback);
  if (freenect_set_depth_mode(dev_, mode) < 0 || freenect_start_depth(dev_) < 0)
    return fail("cannot start the depth stream");
  last_frame_ = ros::WallTime::now();
  connected_ = true;
  std::lock_guard<std::mutex> lock(state_mutex_);
  device_state_ = "streaming";
  ++reconnects_;
  ROS_INFO_STREAM(name_ << ": Kinect " << params_.device_index << " streaming "
                        << (use_mm ? "millimetres" : "11-bit disparity (converted with the Kinect model)"));
  return true;
}

void FreenectDriverRos::close() {
  if (dev_) {
    freenect_stop_depth(dev_);
    freenect_close_device(dev_);
    dev_ = nullptr;
  }
  if (ctx_) {
    freenect_shutdown(ctx_);
    ctx_ = nullptr;
  }
  connected_ = false;
}

void FreenectDriverRos::depthCallback(freenect_device* dev, void* depth, uint32_t) {
  static_cast<FreenectDriverRos*>(freenect_get_user(dev))->onDepth(depth);
}

void FreenectDriverRos::onDepth(const void* depth) {
  const auto started = std::chrono::steady_clock::now();
  diagnostics_.received();
  last_frame_ = ros::WallTime::now();
  sensor_msgs::CameraInfo info = info_manager_->getCameraInfo();
  sensor_msgs::ImagePtr image = boost::make_shared<sensor_msgs::Image>();
  image->header.stamp = ros::Time::now();
  image->header.frame_id = params_.frame_id;
  const freenect_frame_mode mode = freenect_get_current_depth_mode(dev_);
  image->width = static_cast<uint32_t>(mode.width);
  image->height = static_cast<uint32_t>(mode.height);
  if (info.width != image->width || info.height != image->height) {
    diagnostics_.droppedBadInput("camera_info is " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                                 ", the depth stream " + std::to_string(mode.width) + "x" +
                                 std::to_string(mode.height));
    return;
  }
  image->encoding = sensor_msgs::image_encodings::TYPE_16UC1;
  image->is_bigendian = 0;
  image->step = image->width * 2;
  image->data.resize(mm_.size() * 2);
  if (converts_disparity_) {
    // Copied first: the frame buffer need not be aligned for uint16_t (fakenect's is not).
    std::memcpy(mm_.data(), depth, image->data.size());
    disparity_.toMillimetres(mm_.data(), mm_.data(), mm_.size());
    std::memcpy(image->data.data(), mm_.data(), image->data.size());
  } else {
    std::memcpy(image->data.data(), depth, image->data.size());
  }
  info.header = image->header;
  depth_pub_.publish(image, boost::make_shared<sensor_msgs::CameraInfo>(info));
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    ++frames_;
  }
  diagnostics_.processed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
}

void FreenectDriverRos::publishState() {
  last_state_ = ros::WallTime::now();
  freenect_update_tilt_state(dev_);
  freenect_raw_tilt_state* state = freenect_get_tilt_state(dev_);
  if (!state) return;
  const ros::Time stamp = ros::Time::now();

  sensor_msgs::JointState joints;
  joints.header.stamp = stamp;
  joints.name.push_back(params_.tilt_joint);
  joints.position.push_back(freenect_get_tilt_degs(state) / kDegrees);
  joint_pub_.publish(joints);

  sensor_msgs::Imu imu;
  imu.header.stamp = stamp;
  imu.header.frame_id = params_.imu_frame_id;
  imu.orientation_covariance[0] = -1.0;  // no orientation, no angular velocity (REP-145)
  imu.angular_velocity_covariance[0] = -1.0;
  freenect_get_mks_accel(state, &imu.linear_acceleration.x, &imu.linear_acceleration.y, &imu.linear_acceleration.z);
  imu_pub_.publish(imu);
}

}  // namespace depth_polygon_nav
