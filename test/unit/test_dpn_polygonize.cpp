// End to end through the dpn tool as users run it: synthetic points -> cluster -> polygonize -> score, with
// the strategies loaded by (short and full) plugin name, and the exit codes for bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "depth_polygon_nav/polygon/polygon_ops.hpp"
#include "depth_polygon_nav/io/json_io.hpp"

using namespace depth_polygon_nav;

namespace {

// dpn is built next to the test executables (devel/lib/depth_polygon_nav/).
std::string dpnPath() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  std::string self(buf, n > 0 ? static_cast<size_t>(n) : 0);
  return self.substr(0, self.rfind('/')) + "/dpn";
}

class Dpn : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/dpn_polygonize_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    ASSERT_EQ(run("synthetic-room --points 6000 --out " + file("room.json") + " --truth " + file("truth.json")), 0);
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  /// Exit status of `dpn ARGS`; its stderr goes to err.txt.
  int run(const std::string& args) const {
    const int status = std::system((dpnPath() + " " + args + " > /dev/null 2> " + file("err.txt")).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string err() const {
    std::ifstream in(file("err.txt"));
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  std::string dir_;
};

}  // namespace

TEST_F(Dpn, ClusterWritesOneLabelPerPoint) {
  ASSERT_EQ(
      run("cluster --points " + file("room.json") + " --method DbscanClustering --min-pts 10 --out " + file("l.json")),
      0)
      << err();
  const auto j = io::readJson(file("l.json"));
  ASSERT_EQ(j.at("labels").size(), 6000u);
  EXPECT_GE(j.at("clusters").get<int>(), 7);
  EXPECT_GT(j.at("eps").get<double>(), 0.0);
  EXPECT_GE(j.at("time_ms").get<double>(), 0.0);
  for (const auto& l : j.at("labels")) {
    ASSERT_GE(l.get<int>(), -1);
    ASSERT_LT(l.get<int>(), j.at("clusters").get<int>());
  }
  ASSERT_EQ(run("cluster --points " + file("room.json") + " --method depth_polygon_nav/KMeansClustering --k 5 --out " +
                file("k.json")),
            0)
      << err();
  EXPECT_EQ(io::readJson(file("k.json")).at("clusters").get<int>(), 5);
}

TEST_F(Dpn, PolygonizeAndScore) {
  for (const std::string hull : {"ConvexHull", "ConcaveHull", "depth_polygon_nav/AlphaShape"}) {
    SCOPED_TRACE(hull);
    ASSERT_EQ(
        run("polygonize --points " + file("room.json") + " --hull " + hull + " --max-edge 0.1 --out " + file("p.json")),
        0)
        << err();
    const auto j = io::readJson(file("p.json"));
    const Polygons polys = io::polygonsFromJson(j);
    EXPECT_GE(polys.size(), 7u);
    for (const auto& p : polys) {
      EXPECT_TRUE(isSimplePolygon(p.vertices)) << "polygon " << p.id;
      EXPECT_GT(signedArea2(p.vertices), 0.0);
    }
    for (const char* stage : {"cluster", "hull", "smooth"}) EXPECT_GE(j.at("time_ms").at(stage).get<double>(), 0.0);
    ASSERT_EQ(run("score --polygons " + file("p.json") + " --truth " + file("truth.json") + " --out " + file("s.json")),
              0)
        << err();
    const auto s = io::readJson(file("s.json"));
    EXPECT_GT(s.at("iou").get<double>(), 0.0);
    EXPECT_LE(s.at("iou").get<double>(), 1.0);
    // Every true footprint is covered: the furniture outlines are closed.
    EXPECT_NEAR(s.at("intersection_m2").get<double>(), s.at("truth_m2").get<double>(), 0.05);
  }
}

TEST_F(Dpn, BadInputGetsOneClearLine) {
  EXPECT_EQ(run("cluster --points " + file("room.json") + " --method NoSuch --out " + file("x.json")), 1);
  EXPECT_NE(err().find("unknown strategy 'depth_polygon_nav/NoSuch'"), std::string::npos) << err();
  EXPECT_EQ(run("cluster --points " + file("room.json") + " --epss 3 --out " + file("x.json")), 2);
  EXPECT_NE(err().find("unknown option --epss"), std::string::npos) << err();
  EXPECT_EQ(
      run("cluster --points " + file("room.json") + " --method AffinityPropagationClustering --out " + file("x.json")),
      1);
  EXPECT_NE(err().find("max_points"), std::string::npos) << err();
  EXPECT_EQ(run("polygonize --points " + file("missing.json") + " --out " + file("x.json")), 1);
  EXPECT_NE(err().find("cannot open"), std::string::npos) << err();
  EXPECT_EQ(run("polygonize --points " + file("room.json") + " --max-edge -1 --out " + file("x.json")), 1);
  EXPECT_NE(err().find("max_edge"), std::string::npos) << err();
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
