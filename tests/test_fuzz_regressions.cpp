// Replays the inputs the fuzzer (tests/fuzz/) found and the seed corpus it starts from: each must either parse or be
// refused with an InputError that names the input -- never crash, hang or throw anything else. Under
// `scripts/test --sanitize` this also checks that none of them touches memory it should not.
#include "pcl_haptic/io/pcd_stream.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using pcl_haptic::io::InputError;

namespace {

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string contentOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

enum class Outcome { parsed, refused };

// Runs the reader; fails the test on anything but success or an InputError naming the input.
Outcome parse(const fs::path& file) {
  const std::string name = file.filename().string();
  pcl::PCLPointCloud2 cloud;
  try {
    pcl_haptic::io::parsePCD(contentOf(file), name, cloud);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << "message does not name the input: " << e.what();
    return Outcome::refused;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return Outcome::refused;
  }
  EXPECT_EQ(cloud.data.size(), std::size_t{cloud.width} * cloud.height * cloud.point_step);
  return Outcome::parsed;
}

}  // namespace

TEST(FuzzRegressions, EachFoundInputIsParsedOrRefused) {
  const auto files = filesIn(fs::path(PCL_HAPTIC_TEST_DATA_DIR) / "fuzz_regressions");
  ASSERT_FALSE(files.empty());
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    parse(file);
  }
}

TEST(FuzzRegressions, DataKeywordWithoutSpaceIsRefused) {
  // PCL's readHeader threw std::out_of_range out of parsePCD for "DATA<byte>ascii" (the first fuzzer finding).
  const fs::path file = fs::path(PCL_HAPTIC_TEST_DATA_DIR) / "fuzz_regressions" / "data_keyword_without_space.pcd";
  EXPECT_EQ(parse(file), Outcome::refused);
}

TEST(FuzzRegressions, PointCountBeyondLongLongIsRefused) {
  // "POINTS 11e300": the size check refused it, but formatting the count for its message cast 1.1e301 to long long
  // (undefined; UBSan aborted).
  const fs::path file = fs::path(PCL_HAPTIC_TEST_DATA_DIR) / "fuzz_regressions" / "points_count_beyond_long_long.pcd";
  EXPECT_EQ(parse(file), Outcome::refused);
}

TEST(FuzzSeedCorpus, ValidSeedsParseAndBrokenOnesAreRefused) {
  // The seeds are only useful if they are what their names say (tests/fuzz/make-corpus.sh writes them).
  const auto files = filesIn(fs::path(PCL_HAPTIC_TEST_DATA_DIR) / ".." / "fuzz" / "corpus");
  ASSERT_GE(files.size(), 20u);
  for (const auto& file : files) {
    const std::string name = file.filename().string();
    SCOPED_TRACE(name);
    const bool broken = name.rfind("short_", 0) == 0 || name.rfind("no_", 0) == 0;
    EXPECT_EQ(parse(file), broken ? Outcome::refused : Outcome::parsed);
  }
}
