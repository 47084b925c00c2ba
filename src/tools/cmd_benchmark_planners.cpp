// dpn benchmark-planners: every planner on every scenario; length, time, clearance and success into
// JSON + CSV, and a PNG plot through scripts/plot_planner_benchmark.py.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/sim/random_world.hpp"
#include "depth_polygon_nav/sim/rooms_world.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/io/path_json.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "command.hpp"

namespace depth_polygon_nav::tools {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "usage: dpn benchmark-planners --scenarios DIR|random:N --out PREFIX [options]\n"
    "\n"
    "Runs every planner on every scenario and writes PREFIX.json, PREFIX.csv and PREFIX.png (length, time,\n"
    "clearance, success per planner per scenario). Every path is verified with the independent path checker;\n"
    "a path that fails it counts as a failure.\n"
    "  --scenarios DIR     *.json scenario files ({\"polygons\", \"start\", \"goal\", \"radius\"[, "
    "\"safety_radius\"]})\n"
    "  --scenarios random:N  N random worlds (--polygons P, default 25; --radius R, default 0.2; --seed S)\n"
    "  --scenarios rooms:N   N furnished rooms worlds, from the first room to the last (--rooms K: K x K rooms,\n"
    "                      default 3; --radius, --seed as above)\n"
    "  --planners LIST     comma-separated from: ours, grid_astar, ompl_rrtstar, ompl_prmstar, ompl_bitstar,\n"
    "                      ompl_informedrrtstar, ompl_rrtconnect (default "
    "ours,grid_astar,ompl_rrtstar,ompl_rrtconnect)\n"
    "  --time-budget S     budget of every planner in seconds (default 1)\n"
    "  --repeat K          timing runs of the deterministic planners, the median is kept (default 5)\n"
    "  --resolution M      grid A* cell size (default 0.05)\n"
    "  --no-plot           skip the PNG\n";

struct PlannerSpec {
  std::string label, type;
  MapParameterSource params;
  bool deterministic;
};

PlannerSpec specFor(const std::string& label, const std::string& resolution) {
  // Repeats of one request would otherwise time the planner's cache: every repeat plans afresh.
  if (label == "ours") {
    const std::map<std::string, std::string> fresh{{"incremental", "false"}};
    return {label, "depth_polygon_nav/TangentVisibilityPlanner", MapParameterSource(fresh), true};
  }
  if (label == "grid_astar")
    return {label, "depth_polygon_nav/GridAStarPlanner", MapParameterSource({{"resolution", resolution}}), true};
  static const std::map<std::string, std::string> ompl{{"ompl_rrtstar", "RRTstar"},
                                                       {"ompl_prmstar", "PRMstar"},
                                                       {"ompl_bitstar", "BITstar"},
                                                       {"ompl_informedrrtstar", "InformedRRTstar"},
                                                       {"ompl_rrtconnect", "RRTConnect"}};
  auto it = ompl.find(label);
  if (it == ompl.end()) throw UsageError("--planners: unknown planner '" + label + "'");
  return {label, "depth_polygon_nav/OmplPlanner", MapParameterSource({{"planner", it->second}}), false};
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// N of "KIND:N" (N > 0).
long scenarioCount(const std::string& src, const std::string& kind) {
  const std::string count = src.substr(kind.size() + 1);
  char* end = nullptr;
  const long n = std::strtol(count.c_str(), &end, 10);
  if (count.empty() || *end != '\0' || n <= 0)
    throw UsageError("--scenarios: '" + kind + ":N' needs N > 0, got '" + src + "'");
  return n;
}

std::vector<io::Scenario> roomsScenarios(const Args& args, long n) {
  std::mt19937 rng(static_cast<unsigned>(args.integer("seed", 1)));
  RoomsWorldOptions o;
  o.rooms_x = o.rooms_y = args.integer("rooms", 3);
  if (o.rooms_x < 1) throw UsageError("--rooms must be >= 1");
  o.radius = args.num("radius", 0.2);
  std::vector<io::Scenario> out;
  try {
    for (long k = 0; k < n; ++k) out.push_back({"rooms_" + std::to_string(k), roomsWorld(o, rng)});
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--scenarios rooms: ") + e.what());
  }
  return out;
}

std::vector<io::Scenario> loadScenarios(const Args& args) {
  const std::string src = args.str("scenarios");
  std::vector<io::Scenario> out;
  if (src.rfind("rooms:", 0) == 0) return roomsScenarios(args, scenarioCount(src, "rooms"));
  if (src.rfind("random:", 0) == 0) {
    const long n = scenarioCount(src, "random");
    std::mt19937 rng(static_cast<unsigned>(args.integer("seed", 1)));
    RandomWorldOptions o;
    o.polygons = args.integer("polygons", 25);
    o.radius = args.num("radius", 0.2);
    o.extent = 10.0;
    o.messy = true;
    for (long k = 0; k < n; ++k) out.push_back({"random_" + std::to_string(k), randomWorld(o, rng)});
    return out;
  }
  if (!fs::is_directory(src))
    throw UsageError("--scenarios: '" + src + "' is neither a directory nor random:N nor rooms:N");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(src))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw UsageError("--scenarios: no *.json files in '" + src + "'");
  for (const auto& f : files) {
    io::Scenario s = io::scenarioFromJson(io::readJson(f.string()), f.string());
    if (s.name == f.string()) s.name = f.stem().string();
    out.push_back(std::move(s));
  }
  return out;
}

fs::path findPlotScript(const Args& args) {
  if (args.has("plot-script")) return args.str("plot-script");
  const char* rpp = std::getenv("ROS_PACKAGE_PATH");
  std::stringstream ss(rpp ? rpp : "");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    for (const fs::path& p : {fs::path(dir) / "depth_polygon_nav" / "scripts", fs::path(dir) / "scripts"}) {
      const fs::path s = p / "plot_planner_benchmark.py";
      if (fs::exists(s)) return s;
    }
  }
  return {};
}

/// Every planner on one scenario: a JSON row and a CSV line per planner, and a line on stdout.
void benchmarkScenario(const io::Scenario& sc, double budget, int repeat, const std::vector<PlannerSpec>& specs,
                       const std::vector<std::shared_ptr<PlannerStrategy>>& planners, nlohmann::json& rows,
                       std::ostringstream& csv) {
  PlanRequest req = sc.request;
  req.time_budget = budget;
  size_t vertices = 0;
  for (const auto& p : req.polygons) vertices += p.vertices.size();
  const PathChecker checker(req.polygons);
  for (size_t k = 0; k < specs.size(); ++k) {
    std::vector<double> times;
    PlanResult res;
    for (int rep = 0; rep < (specs[k].deterministic ? repeat : 1); ++rep) {
      res = planners[k]->plan(req);
      times.push_back(res.stats["time_ms"]);
    }
    std::sort(times.begin(), times.end());
    const double t = times[times.size() / 2];
    bool success = res.status == PlanStatus::kOk;
    std::string status = toString(res.status);
    if (success) {
      const auto rep = checker.check(res.path, req.start, req.goal, req.radius);
      if (!rep.valid) {
        success = false;
        status = "invalid_path";
        std::cerr << sc.name << " / " << specs[k].label << ": path rejected by the checker: " << rep.problem << "\n";
      }
    }
    nlohmann::json row{{"scenario", sc.name},
                       {"planner", specs[k].label},
                       {"status", status},
                       {"success", success},
                       {"time_ms", t},
                       {"vertices", vertices},
                       {"pieces", res.path.pieces.size()}};
    row["length"] = success ? nlohmann::json(res.length) : nlohmann::json(nullptr);
    row["clearance"] = success ? nlohmann::json(res.clearance) : nlohmann::json(nullptr);
    rows.push_back(row);
    csv << sc.name << "," << specs[k].label << "," << status << "," << (success ? 1 : 0) << ",";
    if (success) csv << std::setprecision(9) << res.length;
    csv << "," << std::setprecision(6) << t << ",";
    if (success) csv << std::setprecision(9) << res.clearance;
    csv << "," << vertices << "," << res.path.pieces.size() << "\n";
    std::cout << std::left << std::setw(24) << sc.name << std::setw(22) << specs[k].label << std::setw(20) << status
              << std::right << std::fixed << std::setprecision(3) << std::setw(10) << (success ? res.length : 0.0)
              << " m " << std::setw(10) << t << " ms\n"
              << std::defaultfloat;
  }
}

/// Per planner: success rate, median time, and length relative to "ours" where both found a path.
nlohmann::json summarize(const std::vector<PlannerSpec>& specs, const nlohmann::json& rows) {
  nlohmann::json summary = nlohmann::json::array();
  std::cout << "\n"
            << std::left << std::setw(22) << "planner"
            << "success  median ms  length/ours\n";
  for (const auto& spec : specs) {
    std::vector<double> times, ratios;
    int ok = 0;
    for (const auto& row : rows) {
      if (row["planner"] != spec.label) continue;
      times.push_back(row["time_ms"].get<double>());
      if (!row["success"].get<bool>()) continue;
      ++ok;
      for (const auto& ours : rows)
        if (ours["planner"] == "ours" && ours["scenario"] == row["scenario"] && ours["success"].get<bool>() &&
            ours["length"].get<double>() > 0.0)
          ratios.push_back(row["length"].get<double>() / ours["length"].get<double>());
    }
    std::sort(times.begin(), times.end());
    const double median = times.empty() ? 0.0 : times[times.size() / 2];
    double mean_ratio = 0.0;
    for (double r : ratios) mean_ratio += r / static_cast<double>(ratios.size());
    summary.push_back(
        {{"planner", spec.label},
         {"success", ok},
         {"runs", times.size()},
         {"median_time_ms", median},
         {"mean_length_over_ours", ratios.empty() ? nlohmann::json(nullptr) : nlohmann::json(mean_ratio)}});
    std::cout << std::left << std::setw(22) << spec.label << std::right << std::setw(3) << ok << "/" << std::left
              << std::setw(5) << times.size() << std::right << std::fixed << std::setprecision(3) << std::setw(10)
              << median << std::setw(12) << (ratios.empty() ? 0.0 : mean_ratio) << "\n"
              << std::defaultfloat;
  }
  return summary;
}

int runBenchmarkPlanners(const Args& args) {
  args.allowOnly({"scenarios", "out", "planners", "time-budget", "repeat", "resolution", "no-plot", "seed", "polygons",
                  "radius", "rooms", "plot-script"});
  const std::string out = args.str("out");
  const double budget = args.num("time-budget", 1.0);
  if (!(budget > 0.0)) throw UsageError("--time-budget must be > 0");
  const int repeat = args.integer("repeat", 5);
  if (repeat < 1) throw UsageError("--repeat must be >= 1");
  const auto scenarios = loadScenarios(args);
  std::vector<PlannerSpec> specs;
  for (const auto& l : splitList(args.str("planners", "ours,grid_astar,ompl_rrtstar,ompl_rrtconnect")))
    specs.push_back(specFor(l, args.str("resolution", "0.05")));
  if (specs.empty()) throw UsageError("--planners: empty list");

  StrategyLoader<PlannerStrategy> loader("depth_polygon_nav::PlannerStrategy");
  std::vector<std::shared_ptr<PlannerStrategy>> planners;
  for (const auto& s : specs) planners.push_back(loader.create(s.type, s.label, s.params));

  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream csv;
  csv << "scenario,planner,status,success,length,time_ms,clearance,vertices,pieces\n";
  for (const auto& sc : scenarios) benchmarkScenario(sc, budget, repeat, specs, planners, rows, csv);
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  const nlohmann::json summary = summarize(specs, rows);
  nlohmann::json report{{"time_budget_s", budget}, {"repeat", repeat}, {"results", rows}, {"summary", summary}};
  io::writeJson(out + ".json", report);
  io::writeTextAtomically(out + ".csv", csv.str());
  std::cout << "wrote " << out << ".json, " << out << ".csv\n";
  if (!args.has("no-plot")) {
    const fs::path script = findPlotScript(args);
    if (script.empty())
      throw std::runtime_error("plot script plot_planner_benchmark.py not found (use --plot-script or --no-plot)");
    const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + out + ".json' '" + out + ".png'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plotting failed: " + cmd);
    std::cout << "wrote " << out << ".png\n";
  }
  return 0;
}

}  // namespace

DPN_COMMAND_WITH_FLAGS("benchmark-planners", "compare planners on scenarios: length, time, clearance, success", kUsage,
                       runBenchmarkPlanners, {"no-plot"});

}  // namespace depth_polygon_nav::tools
