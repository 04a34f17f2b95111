// io::OutputFiles: all outputs or none, conflicts found before any work, links written through, causes named.
#include "pcl_haptic/io/mesh_output.h"
#include "pcl_haptic/io/output_files.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <gtest/gtest.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;
using pcl_haptic::io::OutputConflictError;
using pcl_haptic::io::OutputError;
using pcl_haptic::io::OutputFiles;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "output_files_XXXXXX").string();
    path = ::mkdtemp(tmpl.data());
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path), fs::directory_iterator()));
  }
};

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

OutputFiles::Writer text(const std::string& s) {
  return [s](std::ostream& os) { os << s; };
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OutputFiles, NothingReachesTheTargetsBeforeCommit) {
  TempDir dir;
  OutputFiles outputs;
  const auto a = outputs.add("--a", dir / "a.txt");
  const auto b = outputs.add("--b", dir / "b.txt");
  outputs.validate();
  outputs.write(a, text("A"));
  outputs.write(b, text("B"));
  EXPECT_FALSE(fs::exists(dir / "a.txt"));
  EXPECT_FALSE(fs::exists(dir / "b.txt"));
  outputs.commit();
  EXPECT_EQ(contents(dir / "a.txt"), "A");
  EXPECT_EQ(contents(dir / "b.txt"), "B");
  EXPECT_EQ(dir.entries(), 2u);  // no temporary left
}

TEST(OutputFiles, AFailedOutputRemovesTheOthersAndKeepsOldFiles) {
  TempDir dir;
  { std::ofstream(dir / "a.txt") << "old"; }
  {
    OutputFiles outputs;
    const auto a = outputs.add("--a", dir / "a.txt");
    const auto b = outputs.add("--b", dir / "b.txt");
    outputs.write(a, text("new"));
    EXPECT_THROW(outputs.write(b, [](std::ostream&) { throw std::runtime_error("boom"); }), std::runtime_error);
  }  // not committed: the destructor removes the temporaries
  EXPECT_EQ(contents(dir / "a.txt"), "old");
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(OutputFiles, AnOutputNotRequestedIsSkipped) {
  TempDir dir;
  OutputFiles outputs;
  const auto none = outputs.add("--none", "");
  const auto a = outputs.add("--a", dir / "a.txt");
  EXPECT_FALSE(outputs.requested(none));
  outputs.write(none, [](std::ostream&) { FAIL() << "an output that was not asked for was written"; });
  outputs.write(a, text("A"));
  outputs.commit();
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(OutputFiles, TheSameFileTwiceIsAConflict) {
  TempDir dir;
  { std::ofstream(dir / "x.pcd") << "x"; }
  fs::create_symlink(dir / "x.pcd", dir / "link.pcd");
  fs::create_directory(dir.path / "sub");
  const std::vector<std::pair<std::string, std::string>> same = {
      {dir / "x.pcd", dir / "x.pcd"},
      {dir / "x.pcd", dir / "sub/../x.pcd"},
      {dir / "x.pcd", dir / "link.pcd"},
      {dir / "new.pcd", dir / "sub/../new.pcd"},  // not there yet: compared by normalised path
      {"-", "-"},
  };
  for (const auto& [first, second] : same) {
    OutputFiles outputs;
    outputs.add("--first", first);
    outputs.add("--second", second);
    EXPECT_THROW(outputs.validate(), OutputConflictError) << first << " vs " << second;
  }
  OutputFiles distinct;
  distinct.add("--first", dir / "x.pcd");
  distinct.add("--second", dir / "y.pcd");
  distinct.add("--third", "/dev/null");
  distinct.add("--fourth", "/dev/null");  // a device may take several outputs
  EXPECT_NO_THROW(distinct.validate());
}

TEST(OutputFiles, UnwritableDestinationsAreFoundBeforeAnyWrite) {
  TempDir dir;
  fs::create_directory(dir.path / "d");
  const auto check = [&](const std::string& path, const std::string& expected) {
    OutputFiles outputs;
    outputs.add("--out", path);
    const std::string message = messageOf([&] { outputs.validate(); });
    EXPECT_NE(message.find(path + ": " + expected), std::string::npos) << message;
  };
  check(dir / "d", "is a directory");
  check(dir / "nodir/x.pcd", "no such directory");
  check(dir / "d/", "is a directory name");
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(OutputFiles, ALinkIsWrittenThroughAndKept) {
  TempDir dir;
  { std::ofstream(dir / "real.txt") << "old"; }
  ::chmod((dir / "real.txt").c_str(), 0640);
  fs::create_symlink("real.txt", dir.path / "link.txt");  // relative, as `ln -s` makes them
  pcl_haptic::io::writeFileAtomically(dir / "link.txt", text("new"));
  EXPECT_TRUE(fs::is_symlink(dir.path / "link.txt"));
  EXPECT_EQ(contents(dir / "real.txt"), "new");
  struct stat info;
  ASSERT_EQ(::stat((dir / "real.txt").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 07777, 0640u);  // the replaced file keeps its permissions
  EXPECT_EQ(dir.entries(), 2u);
}

TEST(OutputFiles, AFullDeviceIsNamedAsSuch) {
  TempDir dir;
  fs::create_symlink("/dev/full", dir.path / "m.vtk");
  pcl::PolygonMesh mesh;
  pcl::PointCloud<pcl::PointXYZ> points;
  points.push_back({0, 0, 0});
  points.push_back({1, 0, 0});
  points.push_back({0, 1, 0});
  pcl::toPCLPointCloud2(points, mesh.cloud);
  pcl::Vertices triangle;
  triangle.vertices = {0, 1, 2};
  mesh.polygons.push_back(triangle);
  // PCL's saveVTKFile reports success on a full device: the error must come from our side.
  const std::string message = messageOf([&] { pcl_haptic::io::writeMesh(dir / "m.vtk", mesh); });
  EXPECT_NE(message.find(dir / "m.vtk" + ": cannot write: no space left on device"), std::string::npos) << message;
  EXPECT_EQ(message.find(".tmp"), std::string::npos) << message;
}

TEST(OutputFiles, CommitNeedsEveryRequestedOutputWritten) {
  TempDir dir;
  OutputFiles outputs;
  outputs.add("--a", dir / "a.txt");
  EXPECT_THROW(outputs.commit(), std::logic_error);
}

TEST(WriteThroughFileName, CopiesWhatTheNamedWriterWrote) {
  std::ostringstream os;
  pcl_haptic::io::writeThroughFileName(os, [](const std::string& path) { std::ofstream(path) << "by name"; });
  EXPECT_EQ(os.str(), "by name");
}

TEST(DescribeErrno, SaysTheCauseInLowerCase) {
  EXPECT_EQ(pcl_haptic::io::describeErrno(ENOSPC), "no space left on device");
  EXPECT_EQ(pcl_haptic::io::describeErrno(EACCES), "permission denied");
}
