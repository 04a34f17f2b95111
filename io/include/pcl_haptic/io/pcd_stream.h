/*
 * PCD through files and pipes.
 *
 * PCL's own file functions hang on a pipe (loadPCDFile("/dev/stdin")) or throw (savePCDFile("/dev/stdout")).
 * These functions read the whole input into memory and parse it with PCDReader's stream/buffer API, and write
 * through PCDWriter's std::ostream API, so that "-" (stdin/stdout) works like any path. Every failure throws
 * pcl_haptic::io::InputError (or OutputError) whose message names the input and the problem.
 */
#pragma once

#include "pcl_haptic/common/exceptions.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>

namespace pcl_haptic {
namespace io {

/// An input that cannot be read or is not a valid PCD; what() names the input.
class InputError : public pcl_haptic::Exception {
 public:
  using Exception::Exception;
};

/// An output that cannot be written; what() names the output.
class OutputError : public pcl_haptic::Exception {
 public:
  using Exception::Exception;
};

enum class PCDEncoding { ascii, binary, binary_compressed };

/// Parses "ascii", "binary" or "binary_compressed"; throws std::invalid_argument otherwise.
PCDEncoding parseEncoding(const std::string& name);
std::string toString(PCDEncoding encoding);

/// Largest input accepted (bytes); a PCD whose header promises more data than this is refused before allocating.
constexpr std::size_t kMaxPCDBytes = std::size_t{4} << 30;

/// Parses a complete PCD held in memory. `name` is used in error messages only.
/// Checks that the body matches the header (sizes, point count, compressed block) and that x, y, z exist.
void parsePCD(const std::string& bytes, const std::string& name, pcl::PCLPointCloud2& cloud);

/// Reads a PCD from `source`: a path, or "-" for standard input.
void readPCD(const std::string& source, pcl::PCLPointCloud2& cloud);

/// Reads and converts to a point type. Fields missing from the file are left at their defaults.
template <typename PointT>
void readPCD(const std::string& source, pcl::PointCloud<PointT>& cloud) {
  pcl::PCLPointCloud2 blob;
  readPCD(source, blob);
  if (std::size_t{blob.width} * blob.height == 0) {  // PCL 1.13's conversion takes &points[0]: undefined if empty
    cloud.clear();
    cloud.header = blob.header;
    return;
  }
  pcl::fromPCLPointCloud2(blob, cloud);
}

/// Removes the points whose x, y or z is not finite (all other fields are kept). Returns how many were removed.
std::size_t removeNonFinitePoints(pcl::PCLPointCloud2& cloud);

/// Serialises a cloud as PCD into `os`.
void writePCD(std::ostream& os, const pcl::PCLPointCloud2& cloud,
              PCDEncoding encoding = PCDEncoding::binary_compressed);

/// Writes a cloud to `destination`: a path (written to a temporary file, then renamed, so a failure never leaves a
/// truncated file) or "-" for standard output.
void writePCD(const std::string& destination, const pcl::PCLPointCloud2& cloud,
              PCDEncoding encoding = PCDEncoding::binary_compressed);

/// Writes the points of `cloud` at `indices`, with all their fields (the inliers, outliers, ... of a cloud).
void writePCD(const std::string& destination, const pcl::PCLPointCloud2& cloud, const pcl::Indices& indices,
              PCDEncoding encoding = PCDEncoding::binary_compressed);

template <typename PointT>
void writePCD(const std::string& destination, const pcl::PointCloud<PointT>& cloud,
              PCDEncoding encoding = PCDEncoding::binary_compressed) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  writePCD(destination, blob, encoding);
}

/// Writes a file atomically: `writer` fills a temporary file next to `path`, which is then renamed onto `path`.
/// If `writer` throws or the stream fails, the temporary file is removed and `path` is untouched.
/// A `path` that exists and is not a regular file (/dev/null, a FIFO, /dev/stdout) is written in place: a rename
/// would replace the device node itself.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer);

/// Same, for writers that only take a file name (e.g. pcl::io::saveVTKFile): `writer` gets the temporary path.
void writeFileAtomicallyByName(const std::string& path, const std::function<void(const std::string&)>& writer);

/// True for "-", which means standard input or output.
inline bool isStdStream(const std::string& name) { return name == "-"; }

/// How messages and JSON results name an input: "<stdin>" for "-", the path otherwise.
inline std::string displayName(const std::string& input) { return isStdStream(input) ? "<stdin>" : input; }

}  // namespace io
}  // namespace pcl_haptic
