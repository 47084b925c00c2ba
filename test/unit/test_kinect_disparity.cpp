// The Kinect disparity model (perception/kinect_disparity.hpp) and the fakenect dump format the simulator
// writes with it.
#include <gtest/gtest.h>
#include <libfreenect.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "depth_polygon_nav/perception/kinect_disparity.hpp"
#include "depth_polygon_nav/sim/fakenect_recording.hpp"
#include "depth_polygon_nav/sim/kinect_error_model.hpp"

namespace depth_polygon_nav {
namespace {

TEST(KinectDisparity, NoReturnIsZero) {
  const KinectDisparity k;
  EXPECT_EQ(k.millimetres(KinectDisparityModel::kNoReturn), 0);
  EXPECT_EQ(k.millimetres(4000), 0);  // above 11 bits
  EXPECT_EQ(k.disparity(0), KinectDisparityModel::kNoReturn);
  EXPECT_EQ(k.disparity(60000), KinectDisparityModel::kNoReturn);
}

TEST(KinectDisparity, MatchesThePublishedModel) {
  const KinectDisparity k;
  for (int d = 0; d < 2047; ++d) {
    const double z = 1.0 / (KinectDisparityModel::kK1 * d + KinectDisparityModel::kK0);
    if (z > 0 && z <= 10.0)
      EXPECT_NEAR(k.millimetres(static_cast<uint16_t>(d)), 1000.0 * z, 0.5) << "disparity " << d;
    else
      EXPECT_EQ(k.millimetres(static_cast<uint16_t>(d)), 0) << "disparity " << d;
  }
  // The usual landmarks of the fit: about 0.5 m near disparity 600, about 1 m near 760.
  EXPECT_NEAR(k.millimetres(600), 1000.0 / (KinectDisparityModel::kK1 * 600 + KinectDisparityModel::kK0), 0.5);
  EXPECT_GT(k.millimetres(760), 900);
  EXPECT_LT(k.millimetres(760), 1100);
}

TEST(KinectDisparity, MonotonicWherePositive) {
  const KinectDisparity k;
  uint16_t previous = 0;
  int valid = 0;
  for (uint16_t d = 0; d < 2047; ++d) {
    const uint16_t mm = k.millimetres(d);
    if (mm == 0) continue;
    EXPECT_GE(mm, previous) << "disparity " << d;
    previous = mm;
    ++valid;
  }
  EXPECT_GT(valid, 1000);
  EXPECT_EQ(k.nearestMillimetres(), k.millimetres(0));
}

TEST(KinectDisparity, RoundTripsEveryTableDepthAndStaysWithinAStep) {
  const KinectDisparity k;
  for (uint16_t d = 0; d < 2047; ++d) {
    const uint16_t mm = k.millimetres(d);
    if (mm == 0) continue;
    EXPECT_EQ(k.millimetres(k.disparity(mm)), mm) << "disparity " << d;
  }
  // Any depth in range comes back within half a disparity step (|k1| z^2 / 2) plus the mm rounding.
  for (uint16_t mm = 500; mm <= 6000; mm += 7) {
    const double z = mm / 1000.0;
    const double half_step_mm = 1000.0 * std::abs(KinectDisparityModel::kK1) * z * z / 2.0;
    EXPECT_NEAR(k.millimetres(k.disparity(mm)), mm, half_step_mm + 1.0) << mm << " mm";
  }
}

TEST(KinectDisparity, SimulatorUsesTheSameModel) {
  const sim::KinectErrorParams p;
  EXPECT_EQ(p.k0, KinectDisparityModel::kK0);
  EXPECT_EQ(p.k1, KinectDisparityModel::kK1);
  // The simulator's quantised output survives the trip through disparity within a millimetre.
  sim::KinectErrorParams exact = p;
  exact.disparity_sigma = 0.0;
  const sim::KinectErrorModel model(exact);
  const KinectDisparity k;
  std::mt19937 rng(3);
  for (float z = 0.55f; z < 5.9f; z += 0.013f) {
    const uint16_t mm = model.measure(z, sim::Material::kNormal, rng);
    ASSERT_GT(mm, 0);
    EXPECT_NEAR(k.millimetres(k.disparity(mm)), mm, 1.0) << z << " m";
  }
}

TEST(KinectDisparity, RejectsADegenerateFit) {
  EXPECT_THROW(KinectDisparity(3.3, 0.0), ParameterError);
  EXPECT_THROW(KinectDisparity(NAN, -0.003), ParameterError);
}

TEST(FakenectRecording, WritesFakenectsDumpFormat) {
  // The accelerometer dump is the device-state struct fakenect copies byte for byte.
  static_assert(sizeof(freenect_raw_tilt_state) == sim::FakenectRecorder::kStateBytes);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dpn_test_fakenect_recording";
  std::filesystem::remove_all(dir);
  std::vector<uint16_t> mm(640 * 480, 0);
  for (size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<uint16_t>(i % 7 == 0 ? 0 : 600 + (i % 4000));
  {
    sim::FakenectRecorder rec(dir.string());
    rec.depthMillimetres(100.5, mm);
    sim::FakenectState s;
    s.accel_x = -12;
    s.accel_y = 800;
    s.accel_z = 150;
    s.tilt_half_degrees = -20;
    rec.state(100.5, s);
    EXPECT_EQ(rec.frames(), 1u);
    EXPECT_THROW(sim::FakenectRecorder again(dir.string()), std::runtime_error);
  }
  std::ifstream index(dir / "INDEX.txt");
  std::string depth_name, state_name;
  ASSERT_TRUE(std::getline(index, depth_name));
  ASSERT_TRUE(std::getline(index, state_name));
  EXPECT_EQ(depth_name, "d-100.500000-2000000.pgm");
  EXPECT_EQ(state_name, "a-100.500000-2000000.dump");
  EXPECT_FALSE(std::filesystem::exists(dir / "device.json"));

  std::ifstream depth(dir / depth_name, std::ios::binary);
  std::string header;
  std::getline(depth, header);
  EXPECT_EQ(header, "P5 640 480 65535");
  EXPECT_EQ(std::filesystem::file_size(dir / depth_name), header.size() + 1 + 640 * 480 * 2);

  const KinectDisparity k;
  const std::vector<uint16_t> d = sim::readFakenectDepth((dir / depth_name).string());
  ASSERT_EQ(d.size(), mm.size());
  for (size_t i = 0; i < mm.size(); i += 97) {
    if (mm[i] == 0) {
      EXPECT_EQ(d[i], KinectDisparityModel::kNoReturn);
    } else {
      EXPECT_LT(d[i], 2047);
      const double z = mm[i] / 1000.0;
      EXPECT_NEAR(k.millimetres(d[i]), mm[i], 1000.0 * std::abs(KinectDisparityModel::kK1) * z * z / 2 + 1) << i;
    }
  }

  freenect_raw_tilt_state state{};
  std::ifstream a(dir / state_name, std::ios::binary);
  a.read(reinterpret_cast<char*>(&state), sizeof(state));
  ASSERT_EQ(a.gcount(), static_cast<std::streamsize>(sizeof(state)));
  EXPECT_EQ(state.accelerometer_x, -12);
  EXPECT_EQ(state.accelerometer_y, 800);
  EXPECT_EQ(state.accelerometer_z, 150);
  EXPECT_EQ(state.tilt_angle, -20);
  EXPECT_EQ(state.tilt_status, TILT_STATUS_STOPPED);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace depth_polygon_nav
