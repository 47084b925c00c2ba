// The committed fuzz corpus as a regression test: every harness of test/fuzz/ (its LLVMFuzzerTestOneInput,
// compiled here as an ordinary function, see the end of CMakeLists.txt) runs over every file of
// test/fuzz/corpus/<target>/, so an input that once crashed a stage keeps being tried by make test.
// DPN_FUZZ_TARGETS_INC is the file CMake writes with one DPN_FUZZ_TARGET(name) line per harness.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#define DPN_FUZZ_TARGET(name) extern "C" int dpnFuzz_##name(const uint8_t* data, size_t size);
#include DPN_FUZZ_TARGETS_INC
#undef DPN_FUZZ_TARGET

namespace {

namespace fs = std::filesystem;

struct FuzzTarget {
  std::string name;
  int (*entry)(const uint8_t*, size_t);
};

const std::vector<FuzzTarget>& targets() {
  static const std::vector<FuzzTarget> all = {
#define DPN_FUZZ_TARGET(name) {#name, &dpnFuzz_##name},
#include DPN_FUZZ_TARGETS_INC
#undef DPN_FUZZ_TARGET
  };
  return all;
}

std::vector<uint8_t> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FuzzCorpus, EveryTargetHasACorpusAndEveryCorpusATarget) {
  ASSERT_GE(targets().size(), 6u);
  std::set<std::string> names;
  for (const FuzzTarget& t : targets()) {
    names.insert(t.name);
    const fs::path dir = fs::path(DPN_FUZZ_CORPUS_DIR) / t.name;
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    EXPECT_FALSE(fs::is_empty(dir)) << dir;
  }
  for (const auto& entry : fs::directory_iterator(DPN_FUZZ_CORPUS_DIR))
    EXPECT_TRUE(names.count(entry.path().filename().string())) << "corpus without a harness: " << entry.path();
}

class FuzzCorpusReplay : public ::testing::TestWithParam<FuzzTarget> {};

TEST_P(FuzzCorpusReplay, EveryCorpusFileRunsClean) {
  const fs::path dir = fs::path(DPN_FUZZ_CORPUS_DIR) / GetParam().name;
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::vector<uint8_t> bytes = readBytes(entry.path());
    // A harness reports a broken promise (or an unexpected exception escapes) as an exception here.
    EXPECT_NO_THROW(EXPECT_EQ(GetParam().entry(bytes.data(), bytes.size()), 0)) << entry.path();
    ++files;
  }
  EXPECT_GT(files, 0);
}

INSTANTIATE_TEST_SUITE_P(Harnesses, FuzzCorpusReplay, ::testing::ValuesIn(targets()),
                         [](const ::testing::TestParamInfo<FuzzTarget>& info) { return info.param.name; });

}  // namespace
