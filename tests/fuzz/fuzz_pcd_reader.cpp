// libFuzzer target for the PCD reader: parsePCD on arbitrary bytes must either succeed with a self-consistent cloud
// or throw InputError. Any other exception, a crash, a sanitizer report, a leak, a hang or an allocation beyond
// -malloc_limit_mb is a finding (scripts/fuzz runs it; tests/data/fuzz_regressions/ keeps what it found).
#include "pcl_haptic/io/pcd_stream.h"

#include <pcl/console/print.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

namespace {

// A finding that is not a crash: report it and abort so that libFuzzer keeps the input.
[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_pcd_reader: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // PCL prints every header problem on stderr; at millions of inputs that is noise, not information.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pcl_haptic::io;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  pcl::PCLPointCloud2 cloud;
  try {
    parsePCD(bytes, "fuzz.pcd", cloud);
  } catch (const InputError&) {
    return 0;  // refused with a message: the expected outcome for most inputs
  }

  // Accepted: what the tools do next must be safe, which needs the body to match the header exactly.
  if (cloud.data.size() != std::size_t{cloud.width} * cloud.height * cloud.point_step)
    finding("accepted cloud whose data size differs from width * height * point_step");
  if (std::size_t{cloud.width} * cloud.height > 0) {  // PCL 1.13's conversion is undefined for an empty cloud
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(cloud, xyz);
    if (xyz.size() != std::size_t{cloud.width} * cloud.height) finding("conversion to PointXYZ lost points");
  }
  removeNonFinitePoints(cloud);

  // Whatever we accept, we can write and read back (the tools pass clouds on through pipes).
  std::ostringstream os;
  writePCD(os, cloud, PCDEncoding::binary);
  pcl::PCLPointCloud2 again;
  try {
    parsePCD(os.str(), "rewritten.pcd", again);
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    finding("an accepted cloud, written as binary PCD, is refused when read back");
  }
  if (again.data != cloud.data) finding("binary round trip changed the point data");
  return 0;
}
