// The PCD layer: round trips of all three encodings through memory, files and PCL's own reader/writer, and every
// kind of malformed input the reader must refuse with a message naming the input.
#include "pcl_haptic/io/pcd_stream.h"

#include <gtest/gtest.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <streambuf>
#include <sys/stat.h>
#include <thread>

namespace fs = std::filesystem;
using pcl_haptic::io::InputError;
using pcl_haptic::io::PCDEncoding;

namespace {

pcl::PointCloud<pcl::PointXYZINormal> randomCloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  pcl::PointCloud<pcl::PointXYZINormal> cloud;
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointXYZINormal p;
    p.x = u(rng), p.y = u(rng), p.z = u(rng), p.intensity = static_cast<float>(i);
    p.normal_x = u(rng), p.normal_y = u(rng), p.normal_z = u(rng), p.curvature = u(rng);
    cloud.push_back(p);
  }
  return cloud;
}

std::string serialize(const pcl::PCLPointCloud2& blob, PCDEncoding enc) {
  std::ostringstream os;
  pcl_haptic::io::writePCD(os, blob, enc);
  return os.str();
}

std::string errorOf(const std::string& bytes) {
  pcl::PCLPointCloud2 out;
  try {
    pcl_haptic::io::parsePCD(bytes, "input.pcd", out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("pcl_haptic_test_" + std::to_string(std::random_device{}()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

const char* kAsciiHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
    "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n";

}  // namespace

class EncodingTest : public ::testing::TestWithParam<PCDEncoding> {};

TEST_P(EncodingTest, RoundTripKeepsEveryFieldExactly) {
  const auto cloud = randomCloud(257, 7);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  pcl::PCLPointCloud2 back;
  pcl_haptic::io::parsePCD(serialize(blob, GetParam()), "mem", back);
  pcl::PointCloud<pcl::PointXYZINormal> out;
  pcl::fromPCLPointCloud2(back, out);
  ASSERT_EQ(out.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    // ASCII carries 8 significant digits; binary encodings are bit-exact.
    const float tol = GetParam() == PCDEncoding::ascii ? 1e-6f : 0.f;
    EXPECT_NEAR(out[i].x, cloud[i].x, tol);
    EXPECT_NEAR(out[i].z, cloud[i].z, tol);
    EXPECT_EQ(out[i].intensity, cloud[i].intensity);
    EXPECT_NEAR(out[i].normal_y, cloud[i].normal_y, tol);
    EXPECT_NEAR(out[i].curvature, cloud[i].curvature, tol);
  }
}

TEST_P(EncodingTest, FilesWeWriteArePCLsAndPCLsAreOurs) {
  TempDir dir;
  const auto cloud = randomCloud(100, 3);
  const std::string ours = (dir.path / "ours.pcd").string();
  pcl_haptic::io::writePCD(ours, cloud, GetParam());
  pcl::PointCloud<pcl::PointXYZINormal> by_pcl;
  ASSERT_EQ(pcl::io::loadPCDFile(ours, by_pcl), 0);
  ASSERT_EQ(by_pcl.size(), cloud.size());
  EXPECT_NEAR(by_pcl[42].y, cloud[42].y, 1e-6f);

  const std::string theirs = (dir.path / "theirs.pcd").string();
  pcl::PCDWriter writer;
  if (GetParam() == PCDEncoding::ascii) writer.writeASCII(theirs, cloud);
  if (GetParam() == PCDEncoding::binary) writer.writeBinary(theirs, cloud);
  if (GetParam() == PCDEncoding::binary_compressed) writer.writeBinaryCompressed(theirs, cloud);
  pcl::PointCloud<pcl::PointXYZINormal> by_us;
  pcl_haptic::io::readPCD(theirs, by_us);
  ASSERT_EQ(by_us.size(), cloud.size());
  EXPECT_NEAR(by_us[0].x, cloud[0].x, 1e-6f);  // the first point is the one a missing seek would lose
  EXPECT_NEAR(by_us[99].normal_z, cloud[99].normal_z, 1e-6f);
}

TEST_P(EncodingTest, EmptyCloudRoundTrips) {
  pcl::PointCloud<pcl::PointXYZ> empty;
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(empty, blob);
  pcl::PCLPointCloud2 back;
  pcl_haptic::io::parsePCD(serialize(blob, GetParam()), "mem", back);
  EXPECT_EQ(back.width * back.height, 0u);
}

TEST_P(EncodingTest, EmptyFileReadsIntoAnEmptyTypedCloud) {
  // The typed reader must not hand an empty cloud to pcl::fromPCLPointCloud2, which is undefined for it in PCL 1.13
  // (scripts/test --sanitize aborts on it); a previous content of the output cloud must not survive either.
  TempDir dir;
  const std::string path = (dir.path / "empty.pcd").string();
  pcl_haptic::io::writePCD(path, pcl::PointCloud<pcl::PointXYZ>(), GetParam());
  pcl::PointCloud<pcl::PointXYZI> out;
  out.push_back(pcl::PointXYZI(1.f));
  pcl_haptic::io::readPCD(path, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(out.width * out.height, 0u);
}

TEST_P(EncodingTest, EveryTruncationIsRefusedNeverCrashes) {
  const auto cloud = randomCloud(20, 5);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  const std::string bytes = serialize(blob, GetParam());
  const std::size_t header_end = bytes.find("DATA");
  ASSERT_NE(header_end, std::string::npos);
  // Cut everywhere inside the body: each cut must be an error, never a crash or a short cloud.
  for (std::size_t cut = header_end + 20; cut + 1 < bytes.size(); cut += 7) {
    const std::string message = errorOf(bytes.substr(0, cut));
    if (GetParam() == PCDEncoding::ascii && message.empty()) {
      // A cut inside the last number leaves a shorter but well-formed value; anything else must be refused.
      continue;
    }
    EXPECT_NE(message.find("input.pcd"), std::string::npos) << "cut at " << cut << ": " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, EncodingTest,
                         ::testing::Values(PCDEncoding::ascii, PCDEncoding::binary, PCDEncoding::binary_compressed),
                         [](const auto& info) { return pcl_haptic::io::toString(info.param); });

TEST(PCDReader, RefusesWhatIsNotAPointCloud) {
  EXPECT_NE(errorOf("").find("is empty"), std::string::npos);
  EXPECT_NE(errorOf("hello world\n").find("input.pcd"), std::string::npos);
  EXPECT_NE(errorOf(std::string(1000, '\0')).find("input.pcd"), std::string::npos);
  EXPECT_NE(errorOf("ply\nformat ascii 1.0\nelement vertex 0\nend_header\n").find("input.pcd"), std::string::npos);
}

TEST(PCDReader, RefusesCloudsWithoutXYZ) {
  const std::string no_z =
      "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n";
  EXPECT_NE(errorOf(no_z).find("'z'"), std::string::npos);
  const std::string double_x =
      "VERSION 0.7\nFIELDS x y z\nSIZE 8 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_NE(errorOf(double_x).find("4-byte float"), std::string::npos);
}

TEST_P(EncodingTest, BodyBytesThatLookLikeHeaderLinesAreData) {
  // PCL's readHeader keeps reading lines after DATA as long as they are comments or keywords: a binary point whose
  // bytes spell "#\nFIELDS q\nPOINTS 9\n" re-defined the header (found by the fuzzer's write/read round trip).
  // The reader hands PCL the header alone, so these bytes stay point data.
  const std::string text = "#\nFIELDS q\nPOINTS 9\n";  // 20 bytes: x y z (3 finite floats) and an 8-byte tag
  pcl::PCLPointCloud2 blob;
  blob.width = 1;
  blob.height = 1;
  blob.point_step = 20;
  blob.row_step = 20;
  for (const char* axis : {"x", "y", "z"}) {
    pcl::PCLPointField f;
    f.name = axis;
    f.offset = static_cast<std::uint32_t>(4 * blob.fields.size());
    f.datatype = pcl::PCLPointField::FLOAT32;
    f.count = 1;
    blob.fields.push_back(f);
  }
  pcl::PCLPointField tag;
  tag.name = "tag";
  tag.offset = 12;
  tag.datatype = pcl::PCLPointField::UINT8;
  tag.count = 8;
  blob.fields.push_back(tag);
  blob.data.assign(text.begin(), text.end());
  pcl::PCLPointCloud2 back;
  pcl_haptic::io::parsePCD(serialize(blob, GetParam()), "mem", back);
  ASSERT_EQ(back.fields.size(), 4u);
  if (GetParam() != PCDEncoding::ascii) {
    EXPECT_EQ(back.data, blob.data);  // ASCII rounds the floats
  }
  EXPECT_EQ(back.width * back.height, 1u);
}

TEST(PCDReader, RefusesFieldsThatShareBytes) {
  // No TYPE line: PCL keeps every field a float, and SIZE 0 puts y on x's bytes (found by the fuzzer: the cloud
  // parsed with y == x, and our own binary writer could not express it).
  const std::string overlapping = "FIELDS x y z\nSIZE 0 4 4\nPOINTS 1\nDATA ascii\n1 2 3\n";
  // Refused at the SIZE line now, before PCL lays the fields out.
  EXPECT_NE(errorOf(overlapping).find("line 2: SIZE of field 'x' is '0' (expected 1, 2, 4 or 8)"), std::string::npos);
}

TEST(PCDReader, RefusesHeaderThatContradictsBody) {
  // Header says 3 points, body has 2.
  EXPECT_NE(errorOf(std::string(kAsciiHeader) + "1 2 3\n4 5 6\n").find("input.pcd"), std::string::npos);
  // WIDTH x HEIGHT disagrees with POINTS.
  std::string bad = kAsciiHeader;
  bad.replace(bad.find("WIDTH 3"), 7, "WIDTH 4");
  EXPECT_NE(errorOf(bad + "1 2 3\n4 5 6\n7 8 9\n").find("input.pcd"), std::string::npos);
}

TEST(PCDReader, RefusesAbsurdPointCountWithoutAllocatingIt) {
  std::string huge = kAsciiHeader;
  huge.replace(huge.find("POINTS 3"), 8, "POINTS 2000000000");
  huge.replace(huge.find("WIDTH 3"), 7, "WIDTH 2000000000");
  EXPECT_NE(errorOf(huge + "1 2 3\n").find("claims 2000000000 points of 12 bytes, more than the 4 GiB"),
            std::string::npos);
  // A count beyond any integer type is reported as written, not cast (which was undefined: found by the fuzzer).
  std::string absurd = kAsciiHeader;
  absurd.replace(absurd.find("POINTS 3"), 8, "POINTS 1e300");
  EXPECT_NE(errorOf(absurd + "1 2 3\n").find("POINTS is '1e300' (expected a whole number"), std::string::npos);
}

TEST(PCDReader, BoundsPCLsAllocationTheWayPCLReadsTheHeader) {
  // PCL sizes its buffer at the POINTS line from rules looser than the format; each of these made it allocate
  // gigabytes (or read out of bounds) before anything checked the body.
  const std::string body = "DATA ascii\n1 2 3\n";
  // FIELDS without SIZE: PCL assumes 4 bytes per field (found by the fuzzer).
  EXPECT_NE(errorOf("FIELDS x y z a b c d e\nPOINTS 21474836474\n" + body).find("expected a whole number up to 4294967295"),
            std::string::npos);
  // Keywords match by prefix in PCL: here they must match exactly.
  EXPECT_NE(errorOf("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTSX 2000000000\n" + body).find("unknown header keyword 'POINTSX'"),
            std::string::npos);
  // Keywords may not repeat (PCL would take the last POINTS).
  EXPECT_NE(errorOf("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nPOINTS 2000000000\n" + body)
                .find("more than one POINTS"),
            std::string::npos);
  // A negative SIZE wraps PCL's point_step to ~4 GiB, even for one point.
  EXPECT_NE(errorOf("FIELDS x y z\nSIZE 4 4 -9\nTYPE F F F\nPOINTS 1\n" + body).find("SIZE of field 'z' is '-9'"),
            std::string::npos);
  EXPECT_NE(errorOf("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 -1\nPOINTS 1\n" + body).find("COUNT of field 'z' is '-1'"),
            std::string::npos);
  // A second FIELDS line with more fields makes PCL index its SIZE table out of bounds.
  EXPECT_NE(errorOf("FIELDS x y z\nSIZE 4 4 4\nFIELDS a b c d e f\nTYPE F F F F F F\nPOINTS 1\n" + body)
                .find("more than one FIELDS"),
            std::string::npos);
  // WIDTH x HEIGHT = 65536 x 65537 wraps to POINTS 65536 in PCL's 32-bit check; we must not allocate 51 GB for it.
  EXPECT_NE(errorOf("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 65536\nHEIGHT 65537\n"
                    "POINTS 65536\n" + body)
                .find("WIDTH x HEIGHT (65536 x 65537)"),
            std::string::npos);
}

TEST(PCDReader, ReadsAsciiFirstPointAndNaN) {
  pcl::PCLPointCloud2 blob;
  pcl_haptic::io::parsePCD(std::string(kAsciiHeader) + "1 2 3\nnan 5 6\n7 8 9\n", "mem", blob);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud[0].x, 1.f);
  EXPECT_TRUE(std::isnan(cloud[1].x));
  EXPECT_EQ(pcl_haptic::io::removeNonFinitePoints(blob), 1u);
  pcl::fromPCLPointCloud2(blob, cloud);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud[1].z, 9.f);
}

TEST(PCDReader, MissingFileIsNamed) {
  pcl::PCLPointCloud2 blob;
  try {
    pcl_haptic::io::readPCD("/nonexistent/cloud.pcd", blob);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cloud.pcd"), std::string::npos);
  }
}

TEST(RemoveNonFinite, KeepsOtherFieldsOfSurvivors) {
  auto cloud = randomCloud(10, 1);
  cloud[3].y = std::numeric_limits<float>::quiet_NaN();
  cloud[7].z = std::numeric_limits<float>::infinity();
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  EXPECT_EQ(pcl_haptic::io::removeNonFinitePoints(blob), 2u);
  pcl::PointCloud<pcl::PointXYZINormal> out;
  pcl::fromPCLPointCloud2(blob, out);
  ASSERT_EQ(out.size(), 8u);
  EXPECT_EQ(out[3].intensity, 4.f);  // point 3 is gone: its successor moved up with its own fields
  EXPECT_EQ(out[7].intensity, 9.f);
  EXPECT_TRUE(out.is_dense);
}

TEST(WriteSubset, WritesThePointsAtTheIndicesWithAllTheirFields) {
  const auto cloud = randomCloud(10, 2);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  TempDir dir;
  const std::string path = (dir.path / "part.pcd").string();
  pcl_haptic::io::writePCD(path, blob, pcl::Indices{7, 2, 5}, PCDEncoding::binary);
  pcl::PointCloud<pcl::PointXYZINormal> out;
  pcl_haptic::io::readPCD(path, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].intensity, 7.f);  // in the order of the indices
  EXPECT_EQ(out[1].intensity, 2.f);
  EXPECT_EQ(out[2].curvature, cloud[5].curvature);
}

TEST(AtomicWrite, FailedWriterLeavesTargetUntouched) {
  TempDir dir;
  const std::string target = (dir.path / "out.pcd").string();
  { std::ofstream(target) << "previous"; }
  EXPECT_THROW(pcl_haptic::io::writeFileAtomically(target,
                                                   [](std::ostream& os) {
                                                     os << "half";
                                                     throw std::runtime_error("boom");
                                                   }),
               std::runtime_error);
  std::ifstream in(target);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "previous");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1);  // no temp left
}

TEST(AtomicWrite, SpecialFilesAreWrittenInPlaceNotReplaced) {
  // Renaming a temporary file onto /dev/null would turn the device into a regular file (it happened): a FIFO
  // stands in for it here, with a reader on the other end.
  TempDir dir;
  const std::string fifo = (dir.path / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    received.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  });
  pcl_haptic::io::writeFileAtomically(fifo, [](std::ostream& os) { os << "payload"; });
  struct stat info;
  const bool still_fifo = ::stat(fifo.c_str(), &info) == 0 && S_ISFIFO(info.st_mode);
  if (!still_fifo) {
    reader.detach();  // it waits on the replaced FIFO forever; the process exit ends it
    FAIL() << "the FIFO was replaced by a regular file";
  }
  reader.join();
  EXPECT_EQ(received, "payload");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1);  // no temp left
}

TEST(AtomicWrite, UnwritableDirectoryIsAnError) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back({1, 2, 3});
  EXPECT_THROW(pcl_haptic::io::writePCD("/nonexistent/dir/out.pcd", cloud), std::runtime_error);
}

// ---- Strict reading: a body that does not match its header is refused, naming the line (ASCII) or byte offset ----

namespace {

// kAsciiHeader has 11 lines: its first body row is line 12.
constexpr int kFirstBodyLine = 12;

std::string withData(const std::string& header, const std::string& kind) {
  std::string h = header;
  h.replace(h.find("DATA ascii"), 10, "DATA " + kind);
  return h;
}

std::string xyzPCD(PCDEncoding encoding, std::size_t points = 3) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (std::size_t i = 0; i < points; ++i) cloud.push_back(pcl::PointXYZ(0.1f * i, 0.2f, 0.3f));
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  return serialize(blob, encoding);
}

// Where the body starts: just after the DATA line.
std::size_t bodyOffset(const std::string& pcd) { return pcd.find('\n', pcd.find("\nDATA ") + 1) + 1; }

void expectRefused(const std::string& bytes, const std::string& expected) {
  const std::string message = errorOf(bytes);
  EXPECT_NE(message.find(expected), std::string::npos) << "expected '" << expected << "' in: " << message;
}

std::string line(int n) { return "input.pcd: line " + std::to_string(n) + ": "; }
std::string byteOffset(std::size_t offset) { return "input.pcd: byte offset " + std::to_string(offset) + ": "; }

}  // namespace

TEST(StrictBinaryBody, AsciiTextUnderDataBinaryIsRefused) {
  // Read as floats, this fitted a plane with rms 2.6e-8 m.
  const std::string header = withData(kAsciiHeader, "binary");
  const std::string text = "0.01 0.02 0.03\n0.04 0.05 0.06\n0.07 0.08 0.09\n";  // 45 bytes; 3 points need 36
  expectRefused(header + text, byteOffset(header.size() + 36) + "unexpected data after the binary body");
  expectRefused(header + text, "looks like ASCII text");
  expectRefused(header + text.substr(0, 20), byteOffset(header.size()) + "the binary body has 20 bytes, the header's 3 points of 12 bytes need 36");
}

TEST(StrictBinaryBody, TrailingBytesAreRefused) {
  const std::string pcd = xyzPCD(PCDEncoding::binary);
  expectRefused(pcd + "x", byteOffset(pcd.size()) + "unexpected data after the binary body");
  expectRefused(pcd + "\n", byteOffset(pcd.size()) + "unexpected data after the binary body");
}

TEST(StrictCompressedBody, JunkAfterTheBlockIsRefused) {
  const std::string pcd = xyzPCD(PCDEncoding::binary_compressed);
  expectRefused(pcd + "junk", byteOffset(pcd.size()) + "unexpected data after the compressed block");
  std::string wrong_size = pcd;
  wrong_size[bodyOffset(pcd) + 4] = 24;  // the uncompressed size: 24 bytes instead of 36
  expectRefused(wrong_size, byteOffset(bodyOffset(pcd) + 4) + "the compressed block holds 24 bytes, the header's 3 points of 12 bytes need 36");
}

TEST_P(EncodingTest, ASecondCloudAfterTheFirstIsAnError) {
  // cat a.pcd b.pcd | tool -: the second cloud was silently dropped.
  const std::string pcd = xyzPCD(GetParam());
  const std::string message = errorOf(pcd + pcd);
  EXPECT_NE(message.find("a second cloud starts here"), std::string::npos) << message;
  if (GetParam() == PCDEncoding::ascii) {
    const int first_line_of_second = static_cast<int>(std::count(pcd.begin(), pcd.end(), '\n')) + 1;
    EXPECT_NE(message.find(line(first_line_of_second)), std::string::npos) << message;
  } else {
    EXPECT_NE(message.find(byteOffset(pcd.size())), std::string::npos) << message;
  }
}

TEST(StrictAsciiBody, ANonNumericTokenNamesTheLineAndTheField) {
  // Silently became 0 before.
  expectRefused(std::string(kAsciiHeader) + "1 2 3\n1 0 abc\n7 8 9\n",
                line(kFirstBodyLine + 1) + "'abc' is not a number (field 'z')");
  expectRefused(std::string(kAsciiHeader) + "1 2 3\n1.5x 0 0\n7 8 9\n", line(kFirstBodyLine + 1) + "'1.5x' is not a number");
}

TEST(StrictAsciiBody, RowsMustHaveOneValuePerFieldElement) {
  expectRefused(std::string(kAsciiHeader) + "1 2 3\n1 0\n7 8 9\n",
                line(kFirstBodyLine + 1) + "expected 3 values (x y z), found 2");
  expectRefused(std::string(kAsciiHeader) + "1 2 3\n4 5 6 7\n7 8 9\n",
                line(kFirstBodyLine + 1) + "expected 3 values (x y z), found 4");
  const std::string counted =
      "FIELDS x y z normal\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 3\nPOINTS 1\nDATA ascii\n0 0 0 1 0\n";
  expectRefused(counted, line(7) + "expected 6 values (x y z normal[3]), found 5");
}

TEST(StrictAsciiBody, RowCountMustBePoints) {
  expectRefused(std::string(kAsciiHeader) + "1 2 3\n4 5 6\n7 8 9\n1 1 1\n",
                line(kFirstBodyLine + 3) + "more points than the header's POINTS 3");
  expectRefused(std::string(kAsciiHeader) + "1 2 3\n4 5 6\n",
                line(kFirstBodyLine + 2) + "the input ends after 2 of the header's 3 points");
}

TEST(StrictAsciiBody, ValuesMustFitTheFieldType) {
  const std::string header =
      "FIELDS x y z finger time\nSIZE 4 4 4 1 8\nTYPE F F F U F\nCOUNT 1 1 1 1 1\nPOINTS 1\nDATA ascii\n";
  expectRefused(header + "0 0 0 300 0\n", line(7) + "'300' is out of range for field 'finger' (U1: 0 to 255)");
  expectRefused(header + "0 0 0 -1 0\n", line(7) + "'-1' is out of range for field 'finger' (U1: 0 to 255)");
  expectRefused(header + "0 0 0 1.5 0\n", line(7) + "'1.5' is not a whole number (field 'finger')");
  expectRefused(header + "0 0 0 nan 0\n", line(7) + "'nan' is not a whole number (field 'finger')");
  expectRefused(header + "1e39 0 0 1 0\n", line(7) + "'1e39' is out of range for field 'x' (F4)");
  expectRefused(header + "0 0 0 1 1e999\n", line(7) + "'1e999' is out of range for field 'time' (F8)");
}

TEST(StrictAsciiBody, AcceptsWhatPCLAndOtherWritersWrite) {
  // NaN and infinities (PCL's "no point"), a leading '+', values too small for the type (rounded to zero, as strtof
  // does), tabs, CRLF line ends and blank lines.
  const std::string header =
      "FIELDS x y z finger time\nSIZE 4 4 4 1 8\nTYPE F F F U F\nCOUNT 1 1 1 1 1\nPOINTS 3\nDATA ascii\n";
  pcl::PCLPointCloud2 blob;
  pcl_haptic::io::parsePCD(header + "nan inf -inf 255 4.9406564584124654e-324\r\n\n+1\t-0.5e-1 1e-50 +0 -1e-400\n"
                                    "1 2 3 7 1e300\n\n",
                           "mem", blob);
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(blob, xyz);
  ASSERT_EQ(xyz.size(), 3u);
  EXPECT_TRUE(std::isnan(xyz[0].x));
  EXPECT_EQ(xyz[0].y, std::numeric_limits<float>::infinity());
  EXPECT_EQ(xyz[1].x, 1.f);
  EXPECT_EQ(xyz[1].y, -0.05f);
  EXPECT_EQ(xyz[1].z, 0.f);
  EXPECT_FALSE(blob.is_dense);
  std::uint8_t finger = 0;
  double time = 0;
  std::memcpy(&finger, blob.data.data() + 12, 1);
  std::memcpy(&time, blob.data.data() + 13, 8);
  EXPECT_EQ(finger, 255);
  EXPECT_EQ(time, 4.9406564584124654e-324);
  std::memcpy(&time, blob.data.data() + blob.point_step + 13, 8);
  EXPECT_EQ(time, 0.0);
}

TEST(StrictHeader, UnknownDataKindIsRefused) {
  // Read as ASCII before.
  expectRefused(withData(kAsciiHeader, "lzma") + "1 2 3\n4 5 6\n7 8 9\n",
                line(11) + "unknown DATA 'lzma' (expected ascii, binary or binary_compressed)");
}

TEST(StrictHeader, EachLineIsCheckedWithItsNumber) {
  expectRefused("hello world\n", line(1) + "unknown header keyword 'hello' (not a PCD file?)");
  // Comments count: the physical line number is the one an editor shows.
  expectRefused("# a comment\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n",
                line(3) + "SIZE has 2 values, FIELDS names 3 fields");
  expectRefused("FIELDS x y z\nSIZE 4 4 3\nPOINTS 1\nDATA ascii\n1 2 3\n",
                line(2) + "SIZE of field 'z' is '3' (expected 1, 2, 4 or 8)");
  expectRefused("FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n",
                line(3) + "field 'z' has TYPE F and SIZE 2 (F takes SIZE 4 or 8)");
  expectRefused("FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nPOINTS 1\nDATA ascii\n1 2 3\n",
                line(3) + "TYPE of field 'z' is 'Q' (expected F, I, U or B)");
  expectRefused("FIELDS x y z\nSIZE 4 4 4\nCOUNT 1 1 0\nPOINTS 1\nDATA ascii\n1 2 3\n",
                line(3) + "COUNT of field 'z' is '0' (expected a whole number from 1)");
  expectRefused("FIELDS x y z\nWIDTH three\nPOINTS 3\nDATA ascii\n1 2 3\n",
                line(2) + "WIDTH is 'three' (expected a whole number up to 4294967295)");
  expectRefused("FIELDS x y z x\nPOINTS 1\nDATA ascii\n1 2 3 4\n", line(1) + "field 'x' is named twice");
  expectRefused("FIELDS x y z\nPOINTS 1\nSIZE 4 4 4\nDATA ascii\n1 2 3\n",
                line(3) + "SIZE after POINTS (the header's lines go VERSION FIELDS SIZE TYPE COUNT WIDTH HEIGHT "
                          "VIEWPOINT POINTS DATA)");
  expectRefused("FIELDS x y z\nVIEWPOINT 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n",
                line(2) + "VIEWPOINT has 3 values (expected 7: tx ty tz qw qx qy qz)");
  expectRefused("FIELDS x y z\nSIZE 4 4 4\nDATA ascii\n", line(3) + "no POINTS line before DATA");
  expectRefused("FIELDS x y z\nPOINTS 1\n", "no DATA line (truncated header?)");
}

TEST(StrictHeader, NothingIsReadPastTheHeaderLimit) {
  // 100 MB of garbage without a newline cost 650 MB before it was refused: the header is capped, and an input that
  // is not PCD at all is refused at its first line.
  struct Endless : std::streambuf {  // an endless input of one byte, counting what the reader takes
    char byte;
    std::size_t taken = 0;
    char buffer[4096];
    explicit Endless(char b) : byte(b) { std::fill(std::begin(buffer), std::end(buffer), b); }
    int_type underflow() override {
      taken += sizeof buffer;
      setg(buffer, buffer, buffer + sizeof buffer);
      return traits_type::to_int_type(byte);
    }
  };
  auto refusal = [](Endless& endless) -> std::string {
    std::istream in(&endless);
    pcl::PCLPointCloud2 blob;
    try {
      pcl_haptic::io::readPCD(in, "endless", blob);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  Endless letters('A');  // refused at its first word, which is longer than any keyword
  EXPECT_NE(refusal(letters).find("endless: line 1: unknown header keyword 'AAAAAAAAAA'"), std::string::npos);
  EXPECT_LE(letters.taken, 4096u);
  Endless comment('#');  // an endless comment: refused at the limit
  EXPECT_NE(refusal(comment).find("endless: the header is longer than 1 MiB"), std::string::npos);
  EXPECT_LE(comment.taken, pcl_haptic::io::kMaxPCDHeaderBytes + 4096);
}

TEST(PCLConsole, ReadingPrintsNothingOfPCLsOwn) {
  // A bad header made a tool print ~70 lines of PCL's before its one error line; a valid empty cloud or a header
  // without HEIGHT printed PCL warnings too. The reader never changes PCL's verbosity (the application's); at L_INFO,
  // PCL's default, nothing of PCL's is printed (L_DEBUG would add PCL's own progress lines, as the user asked).
  std::string many_short_rows = "FIELDS x y z\nPOINTS 70\nDATA ascii\n";
  for (int i = 0; i < 70; ++i) many_short_rows += "1 2\n";
  const std::string bad[] = {many_short_rows, "FIELDS x y z\nSIZE 4 4\nPOINTS 1\nDATA ascii\n1 2 3\n",
                             withData(kAsciiHeader, "binary") + "1 2 3\n"};
  const std::string good[] = {"FIELDS x y z\nPOINTS 1\nDATA ascii\n1 2 3\n", xyzPCD(PCDEncoding::binary, 0),
                              xyzPCD(PCDEncoding::binary_compressed, 0), xyzPCD(PCDEncoding::binary_compressed)};
  pcl::console::setVerbosityLevel(pcl::console::L_INFO);
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  for (const std::string& input : bad) EXPECT_FALSE(errorOf(input).empty());
  for (const std::string& input : good) EXPECT_EQ(errorOf(input), "");
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(pcl::console::getVerbosityLevel(), pcl::console::L_INFO);
  pcl::console::setVerbosityLevel(pcl::console::L_WARN);
  EXPECT_EQ(err, "");
  EXPECT_EQ(out, "");
}

TEST(StrictBinaryBody, PCLsZeroPaddingIsAcceptedOtherBytesAreNot) {
  // PCL's PCLPointCloud2 writers (pcl_convert_pcd_ascii_binary, ...) pad a binary file with zeros to the next page.
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::copyPointCloud(randomCloud(4, 9), cloud);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  const std::string binary = (dir.path / "binary.pcd").string();
  const std::string compressed = (dir.path / "compressed.pcd").string();
  pcl::PCDWriter writer;
  ASSERT_EQ(writer.writeBinary(binary, blob), 0);
  ASSERT_EQ(writer.writeBinaryCompressed(compressed, blob), 0);
  for (const std::string& path : {binary, compressed}) {
    pcl::PointCloud<pcl::PointXYZ> back;
    pcl_haptic::io::readPCD(path, back);
    ASSERT_EQ(back.size(), 4u) << path;
    EXPECT_EQ(back[3].z, cloud[3].z);
  }
  EXPECT_GT(fs::file_size(binary), xyzPCD(PCDEncoding::binary, 4).size());  // the padding is there
  const std::string pcd = xyzPCD(PCDEncoding::binary);
  EXPECT_EQ(errorOf(pcd + std::string(100, '\0')), "");
  expectRefused(pcd + std::string(100, '\0') + "x", byteOffset(pcd.size()) + "unexpected data after the binary body");
  expectRefused(pcd + std::string((64 << 10) + 1, '\0'), byteOffset(pcd.size()) + "unexpected data");
}

TEST(StrictBinaryBody, AClaimFarBeyondTheInputIsRefusedBeforeAllocatingIt) {
  // 10^8 points is within the 4 GiB limit, but not in a 6-byte body.
  std::string header = kAsciiHeader;
  header.replace(header.find("POINTS 3"), 8, "POINTS 100000000");
  header.replace(header.find("WIDTH 3"), 7, "WIDTH 100000000");
  expectRefused(header + "1 2 3\n", "input.pcd: the header claims 100000000 points, far more than the input holds");
  expectRefused(withData(header, "binary") + "1 2 3\n",
                "the binary body has 6 bytes, the header's 100000000 points of 12 bytes need 1200000000");
}
