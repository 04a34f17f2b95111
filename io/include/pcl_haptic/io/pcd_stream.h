/*
 * PCD through files and pipes.
 *
 * PCL's own file functions hang on a pipe (loadPCDFile("/dev/stdin")) or throw (savePCDFile("/dev/stdout")).
 * These functions read from a stream, so that "-" (stdin/stdout) works like any path, and write through PCDWriter's
 * std::ostream API. Reading is strict (docs/formats.md lists the rules): the header is checked line by line as it
 * arrives, and the body must be exactly what the header describes. PCL lays out the fields and decodes binary and
 * LZF bodies; ASCII bodies are parsed here, value by value, for their line numbers. Every failure throws
 * pcl_haptic::io::InputError (or OutputError) whose message names the input, the place and the problem, e.g.
 * "cloud.pcd: line 14: expected 3 values (x y z), found 2" or "<stdin>: byte offset 4144: a second cloud starts
 * here ...". Reading prints nothing of PCL's own and leaves PCL's verbosity alone.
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

/// Largest header accepted (bytes). Real headers are a few hundred bytes (one line per keyword, one word per field);
/// the limit stops the reader from buffering an input that is not PCD at all (100 MB without a newline cost 650 MB).
constexpr std::size_t kMaxPCDHeaderBytes = std::size_t{1} << 20;

/// Parses a complete PCD held in memory: one cloud, nothing after it. `name` is used in error messages only.
/// Checks the header line by line, that the body matches it exactly (sizes, point count, every ASCII value, the
/// compressed block) and that x, y, z exist.
void parsePCD(const std::string& bytes, const std::string& name, pcl::PCLPointCloud2& cloud);

/// Reads one PCD from a stream, with the checks of parsePCD. The header is read line by line (at most
/// kMaxPCDHeaderBytes, refused at its first bad line); the body in chunks, never more than the header describes plus
/// what it takes to tell what follows it.
void readPCD(std::istream& in, const std::string& name, pcl::PCLPointCloud2& cloud);

/// Reads a PCD from `source`: a path, or "-" for standard input (named "<stdin>" in messages).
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
/// truncated file) or "-" for standard output. One output on its own; a tool with several uses io::OutputFiles
/// (output_files.h), which this is a one-output case of.
void writePCD(const std::string& destination, const pcl::PCLPointCloud2& cloud,
              PCDEncoding encoding = PCDEncoding::binary_compressed);

/// Writes the points of `cloud` at `indices`, with all their fields (the inliers, outliers, ... of a cloud).
void writePCD(std::ostream& os, const pcl::PCLPointCloud2& cloud, const pcl::Indices& indices,
              PCDEncoding encoding = PCDEncoding::binary_compressed);
void writePCD(const std::string& destination, const pcl::PCLPointCloud2& cloud, const pcl::Indices& indices,
              PCDEncoding encoding = PCDEncoding::binary_compressed);

template <typename PointT>
void writePCD(std::ostream& os, const pcl::PointCloud<PointT>& cloud,
              PCDEncoding encoding = PCDEncoding::binary_compressed) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  writePCD(os, blob, encoding);
}

template <typename PointT>
void writePCD(const std::string& destination, const pcl::PointCloud<PointT>& cloud,
              PCDEncoding encoding = PCDEncoding::binary_compressed) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  writePCD(destination, blob, encoding);
}

/// Writes a file atomically, as a set of one io::OutputFiles output: `writer` fills a temporary file next to `path`
/// (symbolic links followed), which is then renamed onto it. If `writer` throws or a write fails, the temporary file is
/// removed and `path` is untouched. A device or FIFO (/dev/null, a named pipe) is written in place; "-" is stdout.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer);

/// Same, for writers that only take a file name (e.g. pcl::io::saveVTKFile): `writer` gets the name of an anonymous
/// in-memory file (io::writeThroughFileName), so that its write errors are seen, which PCL's writers do not report.
void writeFileAtomicallyByName(const std::string& path, const std::function<void(const std::string&)>& writer);

/// True for "-", which means standard input or output.
inline bool isStdStream(const std::string& name) { return name == "-"; }

/// How messages and JSON results name an input: "<stdin>" for "-", the path otherwise.
inline std::string displayName(const std::string& input) { return isStdStream(input) ? "<stdin>" : input; }

}  // namespace io
}  // namespace pcl_haptic
