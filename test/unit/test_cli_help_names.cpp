// Every name a `dpn COMMAND --help` offers for a choice (a clustering or hull plugin, a planner, a world model
// mode) is run through the real binary and must be accepted: a help text that names what the command refuses
// sends a newcomer astray.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "run_command.hpp"

namespace fs = std::filesystem;
using depth_polygon_nav::tools::CommandOutput;
using depth_polygon_nav::tools::runCommand;

namespace {

CommandOutput dpn(const std::string& args) { return runCommand(std::string(DPN_TOOL) + " " + args); }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

size_t indentOf(const std::string& line) { return line.find_first_not_of(' '); }

/// What the help says about `option`: where a line starts with it, that line and the deeper indented lines
/// after it; elsewhere (a usage line, a list of options) the text up to the next option or bracket.
std::string optionText(const std::string& help, const std::string& option) {
  const std::vector<std::string> all = lines(help);
  std::string text;
  for (size_t i = 0; i < all.size(); ++i) {
    for (size_t at = all[i].find(option + " "); at != std::string::npos; at = all[i].find(option + " ", at + 1)) {
      const size_t begin = at + option.size();
      if (at == indentOf(all[i])) {
        text += all[i].substr(begin) + "\n";
        for (size_t j = i + 1; j < all.size(); ++j) {
          const size_t indent = indentOf(all[j]);
          if (indent == std::string::npos || indent <= at || all[j].compare(indent, 2, "--") == 0) break;
          text += all[j] + "\n";
        }
      } else {
        const size_t end = std::min(all[i].find(" --", begin), all[i].find(']', begin));
        text += all[i].substr(begin, end == std::string::npos ? std::string::npos : end - begin) + "\n";
      }
    }
  }
  return text;
}

/// The names in an option's text: words with a capital, an underscore or a slash (DbscanClustering,
/// depth_polygon_nav/OmplPlanner, grid_astar, FRA), and plain words that are items of a comma list after a
/// colon ("from: ours, grid_astar"); the placeholders NAME and LIST are not names.
std::set<std::string> namesIn(const std::string& text) {
  std::set<std::string> names;
  static const std::regex word("[A-Za-z][A-Za-z0-9_/]*");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), word); it != std::sregex_iterator(); ++it) {
    const std::string w = it->str();
    if (w == "NAME" || w == "LIST") continue;
    const size_t at = it->position(), end = at + w.size();
    const bool marked =
        std::any_of(w.begin(), w.end(), [](unsigned char c) { return std::isupper(c) || c == '_' || c == '/'; });
    const bool listed = at >= 2 && (text.compare(at - 2, 2, ": ") == 0 || text.compare(at - 2, 2, ", ") == 0) &&
                        end < text.size() && text[end] == ',';
    if (marked || listed) names.insert(w);
  }
  return names;
}

struct Choice {
  std::string command, option;
  std::set<std::string> must_offer;  ///< names the help is known to list: proves the text was found and read
  std::function<std::string(const std::string&)> run;  ///< the command line with the name chosen
  std::set<int> accepted = {0};                        ///< exit codes of a run that took the name
};

class CliHelpNames : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dpn_cli_help_names_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "scenarios");
    fs::create_directories(dir_ / "frames");
    // Two tight groups of points: every clustering method finds something to do.
    std::ofstream points(path("points.json"));
    points << "{\"points\": [";
    for (int i = 0; i < 40; ++i)
      points << (i ? ", " : "") << "[" << (i < 20 ? 1.0 : 3.0) + 0.01 * (i % 5) << ", " << 0.01 * (i % 20 / 5) << "]";
    points << "]}\n";
    points.close();
    fs::copy_file(fs::path(DPN_SOURCE_DIR) / "test/data/planning/two_boxes.json", dir_ / "scenarios/two_boxes.json");
    std::ofstream frame(dir_ / "frames/000.json");
    frame << "{\"points\": [[1.0, 0.0], [1.5, 0.2]], \"view_footprint\": {\"apex\": [0, 0], \"centre_bearing\": 0,"
             " \"bearings\": [-0.5, 0, 0.5], \"near\": [0.5, 0.5, 0.5], \"far\": [3, 3, 3]}}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(CliHelpNames, ExtractsTheNamesOfAnOption) {
  const std::string help =
      "usage: dpn x [--mode A|B] [--other N]\n"
      "  --method NAME   plugin: FooThing (default), BarThing,\n"
      "                  ns/BazThing\n"
      "  --list LIST     comma-separated from: ours, grid_astar (default ours)\n"
      "options: --kind RRTstar|PRMstar, --size M\n";
  EXPECT_EQ(namesIn(optionText(help, "--method")), (std::set<std::string>{"FooThing", "BarThing", "ns/BazThing"}));
  EXPECT_EQ(namesIn(optionText(help, "--list")), (std::set<std::string>{"ours", "grid_astar"}));
  EXPECT_EQ(namesIn(optionText(help, "--kind")), (std::set<std::string>{"RRTstar", "PRMstar"}));
  EXPECT_EQ(namesIn(optionText(help, "--mode")), (std::set<std::string>{"A", "B"}));
  // A short name no command accepts is still a name the check sees.
  EXPECT_EQ(namesIn(optionText("  --method NAME   short (DBSCAN); default DBSCAN\n", "--method")),
            (std::set<std::string>{"DBSCAN"}));
}

TEST_F(CliHelpNames, EveryOfferedNameIsAccepted) {
  const std::string out = " --out " + path("out.json");
  const std::string plan = "plan --polygons " + path("scenarios/two_boxes.json") +
                           " --start 0,0 --goal 5,0.3 --radius 0.2 --time-budget 0.2" + out;
  // dpn plan exits 3 when the planner ran but found no path in its budget (a loaded machine): the name was taken.
  const std::set<int> kPlanned = {0, 3};
  const std::vector<Choice> choices = {
      {"cluster",
       "--method",
       {"DbscanClustering", "AffinityPropagationClustering"},
       [&](const std::string& n) { return "cluster --points " + path("points.json") + out + " --method " + n; }},
      {"polygonize",
       "--clustering",
       {"DbscanClustering", "KMeansClustering"},
       [&](const std::string& n) { return "polygonize --points " + path("points.json") + out + " --clustering " + n; }},
      {"polygonize",
       "--hull",
       {"ConvexHull", "ConcaveHull", "AlphaShape"},
       [&](const std::string& n) { return "polygonize --points " + path("points.json") + out + " --hull " + n; }},
      {"plan",
       "--planner",
       {"depth_polygon_nav/TangentVisibilityPlanner", "depth_polygon_nav/GridAStarPlanner"},
       [&](const std::string& n) { return plan + " --planner " + n; },
       kPlanned},
      {"plan",
       "--ompl-planner",
       {"RRTstar", "RRTConnect"},
       [&](const std::string& n) { return plan + " --planner depth_polygon_nav/OmplPlanner --ompl-planner " + n; },
       kPlanned},
      {"benchmark-planners",
       "--planners",
       {"ours", "grid_astar", "ompl_rrtconnect"},
       [&](const std::string& n) {
         return "benchmark-planners --scenarios " + path("scenarios") + " --out " + path("bench") +
                " --no-plot --repeat 1 --time-budget 0.2 --planners " + n;
       }},
      {"world-model",
       "--mode",
       {"FRA", "AWR"},
       [&](const std::string& n) { return "world-model --frames " + path("frames") + " --mode " + n; }},
  };
  for (const Choice& c : choices) {
    const CommandOutput help = dpn(c.command + " --help");
    ASSERT_EQ(help.exit_code, 0) << help.output;
    const std::set<std::string> names = namesIn(optionText(help.output, c.option));
    for (const std::string& n : c.must_offer)
      EXPECT_TRUE(names.count(n)) << "dpn " << c.command << " --help no longer offers " << c.option << " " << n;
    for (const std::string& n : names) {
      const CommandOutput r = dpn(c.run(n));
      EXPECT_TRUE(c.accepted.count(r.exit_code))
          << "dpn " << c.command << " --help offers " << c.option << " " << n << ", which it refuses:\n"
          << r.output;
    }
  }
}

}  // namespace
