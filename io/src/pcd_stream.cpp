#include "pcl_haptic/io/pcd_stream.h"

#include <pcl/PCLPointField.h>
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <new>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace pcl_haptic {
namespace io {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw InputError(name + ": " + problem);
}

std::string slurp(std::istream& is, const std::string& name) {
  std::string bytes{std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
  if (is.bad()) fail(name, "read error");
  return bytes;
}

// At most how many bytes a body in `bytes` can decode to (an LZF block expands at most ~100x).
double decodableBytes(const std::string& bytes) { return 128.0 * static_cast<double>(bytes.size()) + 1024.0 * 1024.0; }

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// PCL's readHeader allocates POINTS x point_step bytes as soon as it meets the POINTS line, before it knows whether
// the body exists: a 40-byte file that claims 10^10 points would exhaust memory. This scan bounds that allocation by
// what the input could hold, following PCL 1.13's own reading rules (checked against it), which are looser than the
// format: keywords match by prefix ("POINTSx"), FIELDS alone means 4 bytes per field, and a negative SIZE or COUNT
// wraps point_step to ~4 GiB. It also refuses repeated keywords: a second FIELDS line makes PCL read its SIZE table
// out of bounds. PCL still does the parsing. Returns where the header ends (just after the DATA line): PCL would
// go on reading body bytes as header lines after DATA, so parsePCD hands it the header alone.
std::size_t checkClaimedSize(const std::string& bytes, const std::string& name) {
  std::istringstream header(bytes);
  header.imbue(std::locale::classic());
  std::vector<double> sizes;
  double points = 0, point_step = 0;
  std::vector<std::string> seen;
  std::string line;
  while (std::getline(header, line)) {
    if (line.empty()) continue;
    std::istringstream words(line);
    words.imbue(std::locale::classic());
    std::string key;
    if (!(words >> key)) break;
    if (key[0] == '#' || startsWith(key, "VERSION")) continue;
    const char* keyword = nullptr;
    for (const char* k : {"FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"})
      if (startsWith(key, k)) keyword = std::strcmp(k, "COLUMNS") == 0 ? "FIELDS" : k;
    if (!keyword) break;  // where PCL stops reading the header
    if (std::find(seen.begin(), seen.end(), keyword) != seen.end())
      fail(name, std::string("header has more than one ") + keyword + " line (corrupt file)");
    seen.emplace_back(keyword);
    if (std::strcmp(keyword, "DATA") == 0) break;
    std::vector<double> values;  // PCL reads integers; strtod reads at least as much, so the bound stays safe
    for (std::string token; words >> token;) values.push_back(std::strtod(token.c_str(), nullptr));
    const bool negative = std::any_of(values.begin(), values.end(), [](double v) { return !(v >= 0); });
    if (std::strcmp(keyword, "FIELDS") == 0) {
      point_step = std::max(point_step, 4.0 * static_cast<double>(values.size()));
    } else if (std::strcmp(keyword, "SIZE") == 0 || std::strcmp(keyword, "COUNT") == 0) {
      if (negative) fail(name, std::string("header has a negative or invalid ") + keyword);
      if (keyword[0] == 'S') sizes = values;
      double step = 0;
      for (std::size_t i = 0; i < values.size(); ++i)
        step += keyword[0] == 'S' ? values[i] : values[i] * (i < sizes.size() ? sizes[i] : 4.0);
      point_step = std::max(point_step, step);
    } else if (std::strcmp(keyword, "POINTS") == 0 && !values.empty()) {
      points = values[0];
    }
  }
  const double claimed = points * point_step;
  if (!(points >= 0) || claimed > decodableBytes(bytes) || claimed > static_cast<double>(kMaxPCDBytes)) {
    // Only a count in range may become an integer: casting 1e300 (or NaN) to long long is undefined.
    std::ostringstream count;
    count.imbue(std::locale::classic());
    if (points >= 0 && points < 1e15) count << static_cast<long long>(points); else count << points;
    fail(name, "header claims " + count.str() + " points, far more than the input holds (truncated or corrupt file)");
  }
  if (point_step > double{1 << 24}) fail(name, "header describes points of more than 16 MiB each (corrupt file)");
  const auto consumed = header.tellg();
  return consumed < 0 ? bytes.size() : static_cast<std::size_t>(consumed);
}

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& cloud, const std::string& field_name) {
  for (const auto& f : cloud.fields)
    if (f.name == field_name) return &f;
  return nullptr;
}

void checkLayout(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  if (cloud.fields.empty()) fail(name, "not a PCD file (no FIELDS line)");
  if (cloud.point_step == 0) fail(name, "header has zero-sized points");
  for (const auto& f : cloud.fields) {
    const int size = pcl::getFieldSize(f.datatype);
    if (size == 0) fail(name, "field '" + f.name + "' has an unsupported SIZE/TYPE");
    if (f.count == 0) fail(name, "field '" + f.name + "' has COUNT 0");
    if (static_cast<std::uint64_t>(f.offset) + static_cast<std::uint64_t>(size) * f.count > cloud.point_step)
      fail(name, "field '" + f.name + "' lies outside the point (SIZE/COUNT inconsistent)");
  }
  // Fields must not share bytes: with "SIZE 0 4 4" and no TYPE line PCL keeps x and y as floats at offset 0, so
  // y would silently read x's value.
  std::vector<const pcl::PCLPointField*> by_offset;
  for (const auto& f : cloud.fields) by_offset.push_back(&f);
  std::sort(by_offset.begin(), by_offset.end(), [](auto* a, auto* b) { return a->offset < b->offset; });
  for (std::size_t i = 1; i < by_offset.size(); ++i) {
    const auto& prev = *by_offset[i - 1];
    if (prev.offset + static_cast<std::uint64_t>(pcl::getFieldSize(prev.datatype)) * prev.count > by_offset[i]->offset)
      fail(name, "fields '" + prev.name + "' and '" + by_offset[i]->name + "' overlap (SIZE/TYPE/COUNT inconsistent)");
  }
  for (const char* axis : {"x", "y", "z"}) {
    const pcl::PCLPointField* f = findField(cloud, axis);
    if (!f) fail(name, std::string("has no '") + axis + "' field (x, y and z are required)");
    if (f->datatype != pcl::PCLPointField::FLOAT32 || f->count != 1)
      fail(name, std::string("field '") + axis + "' must be a single 4-byte float (TYPE F, SIZE 4, COUNT 1)");
  }
}

void parseBody(const std::string& bytes, const std::string& name, pcl::PCLPointCloud2& cloud, int pcd_version,
               int data_type, unsigned int data_idx) {
  pcl::PCDReader reader;
  // WIDTH x HEIGHT may disagree with POINTS when their product wraps in PCL's 32-bit check: bound it again.
  if (static_cast<double>(cloud.width) * cloud.height * cloud.point_step > decodableBytes(bytes))
    fail(name, "header's WIDTH x HEIGHT (" + std::to_string(cloud.width) + " x " + std::to_string(cloud.height) +
                   ") is far more than the input holds (truncated or corrupt file)");
  const std::size_t expected = static_cast<std::size_t>(cloud.width) * cloud.height * cloud.point_step;
  if (cloud.data.size() != expected) cloud.data.resize(expected);
  if (data_type == 0) {
    std::istringstream is(bytes);
    is.clear();
    is.seekg(data_idx);  // without the seek readBodyASCII loses the first point
    if (reader.readBodyASCII(is, cloud, pcd_version) < 0)
      fail(name, "ASCII body does not match the header (truncated or malformed values)");
    return;
  }
  const auto* map = reinterpret_cast<const unsigned char*>(bytes.data());
  if (data_type == 1) {
    if (bytes.size() < data_idx + expected)
      fail(name, "truncated: binary body has " + std::to_string(bytes.size() - data_idx) + " bytes, header needs " +
                     std::to_string(expected));
  } else {
    // PCL trusts both sizes in the compressed block: check them against the header and the input first.
    if (bytes.size() < std::size_t{data_idx} + 8) fail(name, "truncated: compressed block header missing");
    std::uint32_t compressed_size = 0, uncompressed_size = 0;
    std::memcpy(&compressed_size, map + data_idx, 4);
    std::memcpy(&uncompressed_size, map + data_idx + 4, 4);
    if (uncompressed_size != expected)
      fail(name, "compressed block holds " + std::to_string(uncompressed_size) + " bytes, header needs " +
                     std::to_string(expected));
    if (bytes.size() < std::size_t{data_idx} + 8 + compressed_size)
      fail(name, "truncated: compressed block is shorter than it says");
    if (expected == 0) return;
  }
  if (expected == 0) return;
  if (reader.readBodyBinary(map, cloud, pcd_version, data_type == 2, data_idx) < 0)
    fail(name, "binary body could not be decoded (corrupt data)");
}

}  // namespace

PCDEncoding parseEncoding(const std::string& name) {
  if (name == "ascii") return PCDEncoding::ascii;
  if (name == "binary") return PCDEncoding::binary;
  if (name == "binary_compressed") return PCDEncoding::binary_compressed;
  throw std::invalid_argument("unknown PCD encoding '" + name + "' (ascii, binary or binary_compressed)");
}

std::string toString(PCDEncoding encoding) {
  switch (encoding) {
    case PCDEncoding::ascii: return "ascii";
    case PCDEncoding::binary: return "binary";
    case PCDEncoding::binary_compressed: return "binary_compressed";
  }
  return "?";
}

void parsePCD(const std::string& bytes, const std::string& name, pcl::PCLPointCloud2& cloud) {
  if (bytes.empty()) fail(name, "is empty");
  const std::size_t header_end = checkClaimedSize(bytes, name);
  cloud = pcl::PCLPointCloud2();
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int pcd_version = 0, data_type = 0;
  unsigned int data_idx = 0;
  try {
    std::istringstream is(bytes.substr(0, header_end), std::ios::binary);
    pcl::PCDReader reader;
    if (reader.readHeader(is, cloud, origin, orientation, pcd_version, data_type, data_idx) < 0)
      fail(name, "not a valid PCD header");
    if (data_idx == 0 || data_idx > bytes.size()) fail(name, "not a PCD file (no DATA line)");
    checkLayout(cloud, name);
    parseBody(bytes, name, cloud, pcd_version, data_type, data_idx);
  } catch (const std::bad_alloc&) {
    fail(name, "header claims more data than memory holds");
  } catch (const std::length_error&) {
    fail(name, "header claims more data than memory holds");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // PCL's parser throws on some malformed lines instead of returning -1 (e.g. std::out_of_range for a "DATA" line
    // without a value): that is a refusal of the input too, not an internal error.
    fail(name, std::string("malformed PCD (") + e.what() + ")");
  }
  cloud.row_step = cloud.width * cloud.point_step;
}

void readPCD(const std::string& source, pcl::PCLPointCloud2& cloud) {
  const std::string name = displayName(source);
  std::string bytes;
  if (isStdStream(source)) {
    bytes = slurp(std::cin, name);
  } else {
    std::ifstream file(source, std::ios::binary);
    if (!file) fail(name, std::string("cannot open (") + std::strerror(errno) + ")");
    bytes = slurp(file, name);
  }
  parsePCD(bytes, name, cloud);
}

std::size_t removeNonFinitePoints(pcl::PCLPointCloud2& cloud) {
  const pcl::PCLPointField* fx = findField(cloud, "x");
  const pcl::PCLPointField* fy = findField(cloud, "y");
  const pcl::PCLPointField* fz = findField(cloud, "z");
  if (!fx || !fy || !fz) throw std::invalid_argument("removeNonFinitePoints: cloud has no x, y, z fields");
  const std::size_t n = cloud.data.size() / std::max<std::size_t>(cloud.point_step, 1);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* point = cloud.data.data() + i * cloud.point_step;
    float xyz[3];
    std::memcpy(&xyz[0], point + fx->offset, 4);
    std::memcpy(&xyz[1], point + fy->offset, 4);
    std::memcpy(&xyz[2], point + fz->offset, 4);
    if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) continue;
    if (kept != i) std::memmove(cloud.data.data() + kept * cloud.point_step, point, cloud.point_step);
    ++kept;
  }
  cloud.data.resize(kept * cloud.point_step);
  const std::size_t removed = n - kept;
  if (removed > 0 || cloud.height != 1) {
    cloud.width = static_cast<std::uint32_t>(kept);
    cloud.height = 1;
    cloud.row_step = cloud.width * cloud.point_step;
  }
  cloud.is_dense = true;
  return removed;
}

namespace {

std::string temporaryPathNextTo(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

void writeAscii(std::ostream& os, const pcl::PCLPointCloud2& cloud) {
  // PCL has no stream writer for ASCII: let PCL write a private temporary file and copy it.
  char tmpl[] = "/tmp/pcl_haptic_ascii_XXXXXX";
  const int fd = ::mkstemp(tmpl);
  if (fd < 0) throw OutputError(std::string("cannot create a temporary file: ") + std::strerror(errno));
  ::close(fd);
  const std::string tmp = tmpl;
  pcl::PCDWriter writer;
  const int rc = writer.writeASCII(tmp, cloud, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), 8);
  std::ifstream in(tmp, std::ios::binary);
  if (rc == 0 && in) os << in.rdbuf();
  ::unlink(tmp.c_str());
  if (rc != 0) throw OutputError("PCL could not encode the cloud as ASCII PCD");
}

}  // namespace

void writePCD(std::ostream& os, const pcl::PCLPointCloud2& cloud, PCDEncoding encoding) {
  pcl::PCDWriter writer;
  switch (encoding) {
    case PCDEncoding::ascii:
      writeAscii(os, cloud);
      break;
    case PCDEncoding::binary: {
      // generateHeaderBinary fills the gaps between fields with "_" padding and assumes the fields are sorted by
      // offset (toPCLPointCloud2 does not sort them: PointXYZINormal gets a negative padding COUNT otherwise).
      pcl::PCLPointCloud2 layout;
      layout.width = cloud.width;
      layout.height = cloud.height;
      layout.point_step = cloud.point_step;
      layout.fields = cloud.fields;
      std::sort(layout.fields.begin(), layout.fields.end(),
                [](const auto& a, const auto& b) { return a.offset < b.offset; });
      os << writer.generateHeaderBinary(layout, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity())
         << "DATA binary\n";
      os.write(reinterpret_cast<const char*>(cloud.data.data()), static_cast<std::streamsize>(cloud.data.size()));
      break;
    }
    case PCDEncoding::binary_compressed:
      if (writer.writeBinaryCompressed(os, cloud) != 0)
        throw OutputError("PCL could not encode the cloud as binary_compressed PCD");
      break;
  }
}

void writePCD(const std::string& destination, const pcl::PCLPointCloud2& cloud, PCDEncoding encoding) {
  if (isStdStream(destination)) {
    writePCD(std::cout, cloud, encoding);
    std::cout.flush();
    if (!std::cout) throw OutputError("<stdout>: write failed");
    return;
  }
  writeFileAtomically(destination, [&](std::ostream& os) { writePCD(os, cloud, encoding); });
}

void writePCD(const std::string& destination, const pcl::PCLPointCloud2& cloud, const pcl::Indices& indices,
              PCDEncoding encoding) {
  pcl::PCLPointCloud2 part;
  pcl::copyPointCloud(cloud, indices, part);
  writePCD(destination, part, encoding);
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  writeFileAtomicallyByName(path, [&](const std::string& tmp) {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    if (!os) throw OutputError(path + ": cannot create (" + std::strerror(errno) + ")");
    writer(os);
    os.close();
    if (!os) throw OutputError(path + ": write failed (" + std::strerror(errno) + ")");
  });
}

void writeFileAtomicallyByName(const std::string& path, const std::function<void(const std::string&)>& writer) {
  // Only a regular file (or a new one) can be replaced by a rename: renaming onto /dev/null, a FIFO or
  // /dev/stdout would replace the device node itself. Those are written in place.
  struct stat info;
  if (::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode)) {
    writer(path);
    return;
  }
  const std::string tmp = temporaryPathNextTo(path);
  try {
    writer(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot write (" + why + ")");
  }
}

}  // namespace io
}  // namespace pcl_haptic
