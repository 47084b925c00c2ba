// dpn simulate: a scripted run of the simulated robot written to a rosbag, optionally with ground truth.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "depth_polygon_nav/sim/fakenect_recording.hpp"
#include "depth_polygon_nav/sim/ground_truth_json.hpp"
#include "depth_polygon_nav/sim/sim_yaml.hpp"
#include "depth_polygon_nav/sim_ros/sim_bag.hpp"
#include "command.hpp"

namespace depth_polygon_nav::tools {
namespace {

/// The device state a Kinect tilted by `tilt` (rad, positive = looking down, as the head reports it) would
/// send: its motor angle (positive = up, as libfreenect reports it), and gravity turned from +y towards +z
/// of the accelerometer.
sim::FakenectState kinectState(double tilt) {
  constexpr double kCountsPerG = 819.0;
  sim::FakenectState s;
  s.tilt_half_degrees = static_cast<int8_t>(std::lround(std::clamp(-tilt * 180.0 / M_PI, -31.0, 31.0) * 2.0));
  s.accel_x = 0;
  s.accel_y = static_cast<int16_t>(std::lround(kCountsPerG * std::cos(tilt)));
  s.accel_z = static_cast<int16_t>(std::lround(kCountsPerG * std::sin(tilt)));
  return s;
}

int runSimulate(const Args& args) {
  args.allowOnly({"scene", "script", "out", "seed", "ground-truth", "ground-truth-time", "ground-truth-every", "h-min",
                  "h-max", "compression", "depth-format", "fakenect", "odom-drift", "quiet"});
  const sim::Scene scene = io::loadScene(args.str("scene"));
  const sim::Script script = io::loadScript(args.str("script"));
  const std::string out = args.str("out");
  const int seed = args.integer("seed", 1);
  if (seed < 0) throw UsageError("--seed must be >= 0");
  sim::SimulatorConfig config;
  config.seed = static_cast<uint64_t>(seed);
  if (args.has("odom-drift")) {
    const std::vector<double> drift = args.list("odom-drift", 2);
    config.odometry.scale_error = drift[0];
    config.odometry.yaw_drift = drift[1];
    try {
      config.odometry.validate();
    } catch (const ParameterError& e) {
      throw UsageError(std::string("--odom-drift: ") + e.what());
    }
  }
  ros_conv::SimBagOptions options;
  options.compression = args.str("compression", "lz4");
  options.depth_format = args.str("depth-format", "raw");
  if (options.depth_format != "raw" && options.depth_format != "compressedDepth")
    throw UsageError("--depth-format must be raw or compressedDepth");
  sim::GroundTruthParams band;
  band.h_min = args.num("h-min", band.h_min);
  band.h_max = args.num("h-max", band.h_max);
  if (!(band.h_max > band.h_min)) throw UsageError("--h-max must be above --h-min");

  std::unique_ptr<sim::FakenectRecorder> fakenect;
  if (args.has("fakenect")) {
    const CameraModel& c = config.camera;
    if (c.width != sim::FakenectRecorder::kWidth || c.height != sim::FakenectRecorder::kHeight)
      throw UsageError("--fakenect records 640x480 frames only");
    fakenect = std::make_unique<sim::FakenectRecorder>(args.str("fakenect"));
    options.on_depth = [&fakenect](double stamp, const sim::Simulator& s, const std::vector<uint16_t>& mm) {
      fakenect->depthMillimetres(stamp, mm);
      fakenect->state(stamp, kinectState(s.ptu().tilt()));
    };
  }
  const ros_conv::SimBagSummary summary = ros_conv::writeSimulationBag(scene, script, config, out, options);
  if (args.has("ground-truth")) {
    const double t = args.num("ground-truth-time", 0.0);
    std::vector<double> times;
    if (args.has("ground-truth-every")) {
      const double every = args.num("ground-truth-every");
      if (!(every > 0)) throw UsageError("--ground-truth-every must be positive");
      for (double ts = 0.0; ts <= script.duration() + 1e-9; ts += every) times.push_back(ts);
    }
    io::writeJson(args.str("ground-truth"), io::groundTruthToJson(scene, t, band, times));
  }
  if (!args.has("quiet")) {
    std::cout << "wrote " << out << ": " << summary.end - summary.begin << " s from t=" << summary.begin << "\n";
    for (const auto& [topic, n] : summary.messages) std::cout << "  " << topic << ": " << n << " messages\n";
    if (fakenect) std::cout << "  " << args.str("fakenect") << ": " << fakenect->frames() << " fakenect depth frames\n";
    if (summary.collisions) std::cout << "  robot overlapped an obstacle at " << summary.collisions << " poses\n";
  }
  return 0;
}

}  // namespace

DPN_COMMAND_WITH_FLAGS("simulate", "simulate a scripted run in a scene and write a rosbag",
                       "usage: dpn simulate --scene S.yaml --script T.yaml --out F.bag [options]\n"
                       "  Renders the Kinect (16UC1 mm, 11-bit disparity error model) and the laser along a\n"
                       "  scripted robot and head motion and writes /tf (map->odom->base_footprint), /tf_static\n"
                       "  (base_link->laser), /joint_states, /camera/depth/image_raw, /camera/depth/camera_info\n"
                       "  and /scan. Same scene, script and seed give the same bag.\n"
                       "  --seed N                noise seed (default 1)\n"
                       "  --ground-truth F.json   obstacle footprints in the height band as polygons\n"
                       "  --ground-truth-time T   run time (s) of the ground truth for moving obstacles (0)\n"
                       "  --ground-truth-every S  also footprints every S seconds of the run (\"snapshots\"),\n"
                       "                          for scenes with moving obstacles; run time t is stamp - start_time\n"
                       "  --h-min M --h-max M     height band of the ground truth (0.05, 1.5)\n"
                       "  --compression C         none | lz4 | bz2 (lz4)\n"
                       "  --fakenect DIR          also the depth frames as a fakenect recording (11-bit disparity\n"
                       "                          dumps, INDEX.txt, accelerometer dumps, no registration data),\n"
                       "                          for `fakenect DIR roslaunch depth_polygon_nav kinect.launch`\n"
                       "  --depth-format F        raw | compressedDepth (raw); compressedDepth writes lossless\n"
                       "                          PNG frames on /camera/depth/image_raw/compressedDepth\n"
                       "  --odom-drift S,Y        odometry scale error and yaw drift (rad/m): odom -> base_footprint\n"
                       "                          drifts, map -> odom corrects it (default 0,0: odom = map)\n"
                       "  --quiet                 print nothing\n",
                       runSimulate, {"quiet"});

}  // namespace depth_polygon_nav::tools
