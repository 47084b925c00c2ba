// dpn world-model: runs the world model (thesis 3.1.6) over a sequence of frames offline, e.g. to compare
// the point counts of AWR and FRA after a sweep (the thesis: n_AWR = 52,911 against n_FRA = 23,940).
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>

#include "depth_polygon_nav/ViewFootprintStamped.h"
#include "depth_polygon_nav/world/world_model.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/io/world_file.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "command.hpp"

namespace depth_polygon_nav::tools {
namespace {

const char* const kUsage =
    "usage: dpn world-model --frames DIR_OR_BAG [--mode FRA|AWR] [--resolution R] [--window-radius W]\n"
    "                       [--max-points N] [--first N] [--points-topic T] [--footprint-topic T]\n"
    "                       [--out world.json]\n"
    "\n"
    "Feeds the frames, in order, to the world model and prints per-frame statistics and the final count as\n"
    "JSON: {\"mode\": .., \"frames\": [{\"name\", \"input\", \"added\", \"deduplicated\", \"removed_in_view\",\n"
    "\"removed_outside_window\", \"removed_over_capacity\", \"total\", \"time_ms\"}], \"points\": N, ...}.\n"
    "\n"
    "  --frames DIR       every *.json in DIR, by name: a points file as `dpn project` writes it, with\n"
    "                     \"view_footprint\" (needed by FRA; see io/world_file.hpp) and optionally\n"
    "                     \"robot\": [x, y]\n"
    "  --frames FILE.bag  the clouds on --points-topic (default /obstacle_points), each with the\n"
    "                     ViewFootprintStamped of the same stamp on --footprint-topic (/view_footprint)\n"
    "  --mode             FRA (default) removes what each frame sees first; AWR only adds\n"
    "  --resolution R     dedup grid [m], default 0.01; 0 keeps every point\n"
    "  --window-radius W  [m] around the robot (\"robot\", else the footprint apex); default 0 = no window\n"
    "  --max-points N     cap, default 200000\n"
    "  --first N          only the first N frames (e.g. 6: the thesis's start-up sweep)\n"
    "  --out FILE         also write the final world (points) as a world file\n";

struct Frame {
  std::string name;
  io::FrameFile data;
};

std::vector<Frame> framesFromDirectory(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<Frame> frames;
  for (const auto& f : files) frames.push_back({f.filename().string(), io::readFrameFile(f.string())});
  return frames;
}

std::vector<Frame> framesFromBag(const std::string& path, const std::string& points_topic,
                                 const std::string& footprint_topic) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw io::FileError("cannot read bag '" + path + "': " + e.what());
  }
  std::map<ros::Time, sensor_msgs::PointCloud2::ConstPtr> clouds;
  std::map<ros::Time, ViewFootprintStamped::ConstPtr> footprints;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery({points_topic, footprint_topic}))) {
    if (auto c = m.instantiate<sensor_msgs::PointCloud2>()) clouds[c->header.stamp] = c;
    if (auto f = m.instantiate<ViewFootprintStamped>()) footprints[f->header.stamp] = f;
  }
  if (clouds.empty()) throw io::FileError("bag '" + path + "' has no PointCloud2 on " + points_topic);
  std::vector<Frame> frames;
  for (const auto& [stamp, cloud] : clouds) {
    Frame frame{"t=" + std::to_string(stamp.toSec()), {}};
    frame.data.points = ros_conv::fromCloud(*cloud);
    const auto f = footprints.find(stamp);
    if (f != footprints.end()) {
      frame.data.footprint = ros_conv::fromMsg(*f->second);
      checkFootprint(frame.data.footprint);
      frame.data.robot = frame.data.footprint.apex;
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

int runWorldModel(const Args& args) {
  args.allowOnly({"frames", "mode", "resolution", "window-radius", "max-points", "first", "points-topic",
                  "footprint-topic", "out", "help"});
  MapParameterSource p;
  p.set("mode", args.str("mode", "FRA"));
  p.set("resolution", std::to_string(args.num("resolution", 0.01)));
  p.set("window_radius", std::to_string(args.num("window-radius", 0.0)));
  p.set("max_points", std::to_string(args.integer("max-points", 200000)));
  WorldModelParams params;
  try {
    params = WorldModelParams::from(p);
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  }

  const std::string source = args.str("frames");
  if (!std::filesystem::exists(source)) throw UsageError("--frames: '" + source + "' does not exist");
  const int first = args.integer("first", 0);
  if (first < 0) throw UsageError("--first: must be >= 0 (0: every frame), got " + std::to_string(first));
  std::vector<Frame> frames = std::filesystem::is_directory(source)
                                  ? framesFromDirectory(source)
                                  : framesFromBag(source, args.str("points-topic", "/obstacle_points"),
                                                  args.str("footprint-topic", "/view_footprint"));
  if (frames.empty()) throw UsageError("--frames: no *.json frame files in '" + source + "'");
  if (first > 0 && frames.size() > static_cast<size_t>(first)) frames.resize(static_cast<size_t>(first));

  WorldModel model(params);
  nlohmann::json per_frame = nlohmann::json::array();
  size_t without_footprint = 0;
  double total_ms = 0.0;
  for (const Frame& f : frames) {
    without_footprint += f.data.footprint.empty() ? 1 : 0;
    const auto t0 = std::chrono::steady_clock::now();
    const WorldUpdateStats s = model.update(f.data.points, f.data.footprint, f.data.robot);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    total_ms += ms;
    per_frame.push_back({{"name", f.name},
                         {"input", s.input},
                         {"invalid", s.invalid},
                         {"added", s.added},
                         {"deduplicated", s.deduplicated},
                         {"outside_window", s.outside_window},
                         {"removed_in_view", s.removed_in_view},
                         {"removed_outside_window", s.removed_outside_window},
                         {"removed_over_capacity", s.removed_over_capacity},
                         {"total", s.total},
                         {"time_ms", ms}});
  }
  if (args.has("out")) io::saveWorld(args.str("out"), model, {}, "world");

  nlohmann::json out = {{"mode", toString(params.mode)},
                        {"resolution", params.resolution},
                        {"window_radius", params.window_radius},
                        {"frames", per_frame},
                        {"frames_without_footprint", without_footprint},
                        {"points", model.size()},
                        {"time_ms", total_ms}};
  std::cout << out.dump(2) << "\n";
  if (params.mode == WorldUpdateMode::kFRA && without_footprint > 0)
    std::cerr << "dpn world-model: " << without_footprint << " of " << frames.size()
              << " frames have no footprint; FRA removed nothing for them\n";
  return 0;
}

}  // namespace

DPN_COMMAND("world-model", "accumulate frames in the world model (FRA or AWR) and report the point counts", kUsage,
            runWorldModel);

}  // namespace depth_polygon_nav::tools
