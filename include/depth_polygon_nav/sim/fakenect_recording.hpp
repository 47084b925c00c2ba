// Recordings in the dump format of libfreenect's fakenect (what fakenect-record writes and `fakenect DIR app`
// plays back through its stand-in libfreenect):
//   DIR/INDEX.txt                 one file name per line, in playback order
//   d-<time>-<timestamp>.pgm      a depth frame: the line "P5 640 480 65535\n", then 640x480 little-endian
//                                 uint16 raw 11-bit disparities (2047 = no return), as the device sends them
//   a-<time>-<timestamp>.dump     the device state (freenect_raw_tilt_state, 12 bytes): int16 accelerometer
//                                 x, y, z (819 counts per g), int8 tilt angle (half degrees), a pad byte,
//                                 int32 tilt status
// <time> is seconds ("%f"; playback sleeps by its differences), <timestamp> the device's frame counter.
// No device.json: a recording without registration data, which fakenect plays only as 11-bit disparity.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "depth_polygon_nav/perception/kinect_disparity.hpp"

namespace depth_polygon_nav::sim {

struct FakenectState {
  int16_t accel_x = 0, accel_y = 819, accel_z = 0;  ///< counts; default: at rest, gravity on +y
  int8_t tilt_half_degrees = 0;
  int32_t tilt_status = 0;  ///< 0 stopped, 1 at limit, 4 moving
};

class FakenectRecorder {
 public:
  static constexpr int kWidth = 640, kHeight = 480;
  static constexpr size_t kStateBytes = 12;

  /// Creates `dir` (and parents) and a new INDEX.txt; throws std::runtime_error when it cannot, or when
  /// `dir` already holds a recording.
  explicit FakenectRecorder(const std::string& dir);
  ~FakenectRecorder();
  FakenectRecorder(const FakenectRecorder&) = delete;
  FakenectRecorder& operator=(const FakenectRecorder&) = delete;

  /// A 640x480 depth frame in mm (0 = no return), written as 11-bit disparity; `time` in seconds.
  void depthMillimetres(double time, const std::vector<uint16_t>& mm);
  void state(double time, const FakenectState& s);
  size_t frames() const { return frames_; }

 private:
  std::string dumpName(char type, double time, const char* extension) const;
  void writeFile(const std::string& name, const std::string& header, const std::vector<uint8_t>& bytes);

  std::string dir_;
  std::FILE* index_ = nullptr;
  KinectDisparity model_;
  uint32_t timestamp_ = 0;
  size_t frames_ = 0;
};

/// The raw disparities of one depth dump (tests, tools); throws InputError for a file not in the format.
std::vector<uint16_t> readFakenectDepth(const std::string& path);

}  // namespace depth_polygon_nav::sim
