#include "pcl_haptic/io/pcd_stream.h"

#include "pcl_haptic/io/output_files.h"

#include <pcl/PCLPointField.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <new>
#include <numeric>
#include <sstream>
#include <string_view>
#include <sys/stat.h>
#include <type_traits>
#include <unistd.h>

namespace pcl_haptic {
namespace io {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw InputError(name + ": " + problem);
}

// Where a problem is, as the messages say it: the physical line (header and ASCII body; the first line is 1) or the
// byte offset from the start of the input (binary bodies; the first byte is 0).
std::string atLine(std::size_t line) { return "line " + std::to_string(line) + ": "; }
std::string atByte(std::size_t offset) { return "byte offset " + std::to_string(offset) + ": "; }

// A word of the input, quoted for a message: shortened, and with control bytes escaped (the input may be binary).
std::string quoted(std::string_view word) {
  constexpr std::size_t kShown = 32;
  std::string out = "'";
  for (const char c : word.substr(0, kShown)) {
    if (std::isprint(static_cast<unsigned char>(c))) {
      out += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(c));
      out += escaped;
    }
  }
  return out + (word.size() > kShown ? "...'" : "'");
}

using Words = std::vector<std::string_view>;

// Splits a line into its words on spaces, tabs and carriage returns (PCL's separators; CRs make CRLF files work).
void splitWords(std::string_view line, Words& words) {
  words.clear();
  constexpr std::string_view kSeparators = " \t\r";
  for (std::size_t begin = line.find_first_not_of(kSeparators); begin != std::string_view::npos;) {
    const std::size_t end = std::min(line.find_first_of(kSeparators, begin), line.size());
    words.push_back(line.substr(begin, end - begin));
    begin = line.find_first_not_of(kSeparators, end);
  }
}

std::string joined(Words::const_iterator first, Words::const_iterator last) {
  std::string out;
  for (auto it = first; it != last; ++it) out += (out.empty() ? "" : " ") + std::string(*it);
  return out;
}

// ---- Numbers: one parser for the header's and the ASCII body's values ----

enum class NumberStatus { ok, not_a_number, out_of_range };

bool isNegativeInteger(std::string_view text) {
  return text.size() > 1 && text[0] == '-' &&
         std::all_of(text.begin() + 1, text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The whole of `text` as a T, locale-independent (std::from_chars). A leading '+' is accepted (other writers emit it,
// PCL's reader takes it); floating-point types take "nan", "inf" and "-inf" (PCL writes NaN for "no point"), and a
// value too small for the type rounds to zero or a subnormal, as strtof does; one too large is out of range.
template <typename T>
NumberStatus parseNumber(std::string_view text, T& value) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '+' && text[1] != '-') text.remove_prefix(1);
  const char* first = text.data();
  const char* last = first + text.size();
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range && end == last) {
    if constexpr (std::is_floating_point_v<T>) {
      long double wide = 0;  // tells an underflow (accepted) from an overflow (refused)
      const auto [wide_end, wide_ec] = std::from_chars(first, last, wide);
      if (wide_ec == std::errc() && wide_end == last && std::fabs(wide) <= std::numeric_limits<T>::max()) {
        value = static_cast<T>(wide);
        return NumberStatus::ok;
      }
    }
    return NumberStatus::out_of_range;
  }
  if (ec != std::errc() || end != last) {
    if constexpr (std::is_unsigned_v<T>) {
      if (isNegativeInteger(text)) return NumberStatus::out_of_range;
    }
    return NumberStatus::not_a_number;
  }
  return NumberStatus::ok;
}

// "U1: 0 to 255", "F4": a field type as the header spells it, with its range for integers.
template <typename T>
std::string typeText(char letter) {
  std::string text = letter + std::to_string(sizeof(T));
  if constexpr (std::is_integral_v<T>)
    text += ": " + std::to_string(+std::numeric_limits<T>::min()) + " to " + std::to_string(+std::numeric_limits<T>::max());
  return text;
}

// Parses `word` as one value of `datatype` into `destination`; `finite` becomes false for NaN or an infinity.
template <typename T>
NumberStatus storeValue(std::string_view word, std::uint8_t* destination, bool& finite) {
  T value{};
  const NumberStatus status = parseNumber(word, value);
  if (status != NumberStatus::ok) return status;
  if constexpr (std::is_floating_point_v<T>) finite = finite && std::isfinite(value);
  std::memcpy(destination, &value, sizeof value);
  return status;
}

NumberStatus storeValue(std::string_view word, std::uint8_t datatype, std::uint8_t* destination, bool& finite) {
  using F = pcl::PCLPointField;
  switch (datatype) {
    case F::BOOL: {
      std::uint8_t value = 0;
      const NumberStatus status = parseNumber(word, value);
      if (status == NumberStatus::ok && value > 1) return NumberStatus::out_of_range;
      if (status == NumberStatus::ok) std::memcpy(destination, &value, 1);
      return status;
    }
    case F::INT8: return storeValue<std::int8_t>(word, destination, finite);
    case F::UINT8: return storeValue<std::uint8_t>(word, destination, finite);
    case F::INT16: return storeValue<std::int16_t>(word, destination, finite);
    case F::UINT16: return storeValue<std::uint16_t>(word, destination, finite);
    case F::INT32: return storeValue<std::int32_t>(word, destination, finite);
    case F::UINT32: return storeValue<std::uint32_t>(word, destination, finite);
    case F::INT64: return storeValue<std::int64_t>(word, destination, finite);
    case F::UINT64: return storeValue<std::uint64_t>(word, destination, finite);
    case F::FLOAT32: return storeValue<float>(word, destination, finite);
    case F::FLOAT64: return storeValue<double>(word, destination, finite);
  }
  return NumberStatus::not_a_number;  // not reached: the header parser admits the types above only
}

std::string typeText(std::uint8_t datatype) {
  using F = pcl::PCLPointField;
  switch (datatype) {
    case F::BOOL: return "B1: 0 or 1";
    case F::INT8: return typeText<std::int8_t>('I');
    case F::UINT8: return typeText<std::uint8_t>('U');
    case F::INT16: return typeText<std::int16_t>('I');
    case F::UINT16: return typeText<std::uint16_t>('U');
    case F::INT32: return typeText<std::int32_t>('I');
    case F::UINT32: return typeText<std::uint32_t>('U');
    case F::INT64: return typeText<std::int64_t>('I');
    case F::UINT64: return typeText<std::uint64_t>('U');
    case F::FLOAT32: return typeText<float>('F');
    case F::FLOAT64: return typeText<double>('F');
  }
  return "?";
}

// ---- The header ----

// The keywords in the order PCD 0.7 prescribes ("each header entry must be specified precisely in the above order").
enum Keyword { VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA, kKeywords };
constexpr const char* kKeywordNames[kKeywords] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                                   "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
constexpr std::size_t kLongestKeyword = 9;  // VIEWPOINT
constexpr const char* kKeywordOrder = "VERSION FIELDS SIZE TYPE COUNT WIDTH HEIGHT VIEWPOINT POINTS DATA";

int keywordOf(std::string_view word) {
  if (word == "COLUMNS") return FIELDS;  // PCD 0.5's name, which PCL still reads
  for (int k = 0; k < kKeywords; ++k)
    if (word == kKeywordNames[k]) return k;
  return -1;
}

// A point larger than this is a corrupt header, not data (PCL's largest point types are a few hundred bytes).
constexpr std::uint64_t kMaxPointBytes = std::uint64_t{1} << 24;

// A header, checked: every value parsed, every field's SIZE/TYPE/COUNT valid, WIDTH x HEIGHT = POINTS.
struct PCDHeader {
  std::vector<std::string> fields;
  std::vector<unsigned> sizes;          // bytes per element (default 4)
  std::vector<char> types;              // F, I, U or B (default F)
  std::vector<std::uint32_t> counts;    // elements per field (default 1)
  std::uint32_t width = 0, height = 1, points = 0;
  std::string viewpoint;                // the VIEWPOINT values as written, or empty
  PCDEncoding data = PCDEncoding::ascii;
  std::size_t bytes = 0;                // the header's length: the body starts at this byte offset
  std::size_t lines = 0;                // the header's physical lines: the body's first line is lines + 1

  std::uint64_t pointBytes() const {
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < fields.size(); ++i) total += std::uint64_t{sizes[i]} * counts[i];
    return total;
  }
  std::uint64_t bodyBytes() const { return pointBytes() * points; }
  std::size_t valuesPerPoint() const { return std::accumulate(counts.begin(), counts.end(), std::size_t{0}); }
  // "x y z normal[3]": what one ASCII row holds.
  std::string columns() const {
    constexpr std::size_t kListed = 12;
    std::string out;
    for (std::size_t i = 0; i < fields.size() && i < kListed; ++i)
      out += (i ? " " : "") + fields[i] + (counts[i] > 1 ? "[" + std::to_string(counts[i]) + "]" : "");
    return fields.size() > kListed ? out + " ..." : out;
  }
  // "the header's 3 points of 12 bytes": what a binary body holds.
  std::string claim() const {
    return "the header's " + std::to_string(points) + " points of " + std::to_string(pointBytes()) + " bytes";
  }
  // The header as PCL's readHeader reads it: only what was checked, every keyword spelled out, so that PCL lays out
  // the fields exactly as checked here and has nothing to complain about (and does not read on past DATA).
  std::string forPCL() const {
    std::ostringstream os;
    os.imbue(std::locale::classic());
    auto list = [&os](const char* keyword, const auto& values) {
      os << keyword;
      for (const auto& v : values) os << ' ' << v;
      os << '\n';
    };
    list("FIELDS", fields);
    list("SIZE", sizes);
    list("TYPE", types);
    list("COUNT", counts);
    os << "WIDTH " << width << "\nHEIGHT " << height << '\n';
    if (!viewpoint.empty()) os << "VIEWPOINT " << viewpoint << '\n';
    os << "POINTS " << points << "\nDATA " << toString(data) << '\n';
    return os.str();
  }
};

// Checks a header line by line as it is read, so that the first bad line stops the reading and is named.
class HeaderParser {
 public:
  explicit HeaderParser(const std::string& name) : name_(name) {}

  // Takes the next physical line (without its '\n'). Returns true when it was the DATA line: the header is complete.
  bool take(std::string_view text) {
    ++line_;
    splitWords(text, words_);
    if (words_.empty() || words_[0][0] == '#') return false;  // blank lines and comments
    const int keyword = keywordOf(words_[0]);
    if (keyword < 0)
      failHere("unknown header keyword " + quoted(words_[0]) + (last_ < 0 ? " (not a PCD file?)" : ""));
    const std::string name = kKeywordNames[keyword];
    if (seen_[keyword]) failHere("more than one " + name + " line");
    if (keyword < last_)
      failHere(name + " after " + kKeywordNames[last_] + " (the header's lines go " + kKeywordOrder + ")");
    if (keyword > FIELDS && !seen_[FIELDS]) failHere("no FIELDS line before " + name);
    seen_[keyword] = true;
    last_ = keyword;
    const std::size_t values = words_.size() - 1;
    switch (keyword) {
      case VERSION: expectValues(values, 1, ", e.g. VERSION 0.7"); break;
      case FIELDS: takeFields(); break;
      case SIZE: takeSizes(); break;
      case TYPE: takeTypes(); break;
      case COUNT: takeCounts(); break;
      case WIDTH: header_.width = wholeNumber(name); break;
      case HEIGHT: header_.height = wholeNumber(name); break;
      case VIEWPOINT: takeViewpoint(); break;
      case POINTS: takePoints(); break;
      case DATA: takeData(); break;
    }
    return keyword == DATA;
  }

  // The checked header, once take() returned true; `bytes` is its length.
  PCDHeader finish(std::size_t bytes) {
    if (!seen_[DATA]) fail(name_, "no DATA line (truncated header?)");
    header_.bytes = bytes;
    header_.lines = line_;
    return header_;
  }

 private:
  [[noreturn]] void failHere(const std::string& problem) const { fail(name_, atLine(line_) + problem); }

  void expectValues(std::size_t values, std::size_t expected, const std::string& hint) const {
    if (values != expected)
      failHere(std::string(words_[0]) + " has " + std::to_string(values) + " values (expected " +
               std::to_string(expected) + hint + ")");
  }

  // One value per field (SIZE, TYPE, COUNT).
  void expectOnePerField() const {
    if (words_.size() - 1 != header_.fields.size())
      failHere(std::string(words_[0]) + " has " + std::to_string(words_.size() - 1) + " values, FIELDS names " +
               std::to_string(header_.fields.size()) + " fields");
  }

  void failField(std::size_t i, const std::string& expected) const {
    failHere(std::string(words_[0]) + " of field '" + header_.fields[i] + "' is " + quoted(words_[i + 1]) + " (" +
             expected + ")");
  }

  std::uint32_t wholeNumber(const std::string& keyword) const {
    expectValues(words_.size() - 1, 1, "");
    std::uint32_t value = 0;
    if (parseNumber(words_[1], value) != NumberStatus::ok)
      failHere(keyword + " is " + quoted(words_[1]) + " (expected a whole number up to " +
               std::to_string(std::numeric_limits<std::uint32_t>::max()) + ")");
    return value;
  }

  void takeFields() {
    if (words_.size() < 2) failHere("FIELDS names no field");
    for (auto it = words_.begin() + 1; it != words_.end(); ++it) {
      const std::string field(*it);
      // "_" is PCL's name for padding bytes, which may occur more than once.
      if (field != "_" && std::find(header_.fields.begin(), header_.fields.end(), field) != header_.fields.end())
        failHere("field '" + field + "' is named twice");
      header_.fields.push_back(field);
    }
    // PCL's defaults for the lines a header may leave out (older files have no TYPE and COUNT).
    header_.sizes.assign(header_.fields.size(), 4);
    header_.types.assign(header_.fields.size(), 'F');
    header_.counts.assign(header_.fields.size(), 1);
  }

  void takeSizes() {
    expectOnePerField();
    for (std::size_t i = 0; i < header_.fields.size(); ++i) {
      unsigned size = 0;
      if (parseNumber(words_[i + 1], size) != NumberStatus::ok || (size != 1 && size != 2 && size != 4 && size != 8))
        failField(i, "expected 1, 2, 4 or 8");
      header_.sizes[i] = size;
    }
    size_line_ = line_;
  }

  void takeTypes() {
    expectOnePerField();
    for (std::size_t i = 0; i < header_.fields.size(); ++i) {
      const std::string_view type = words_[i + 1];
      if (type.size() != 1 || std::string_view("FIUB").find(type[0]) == std::string_view::npos)
        failField(i, "expected F, I, U or B");
      header_.types[i] = type[0];
    }
    checkTypesAndSizes();
  }

  // F is 4 or 8 bytes, B (bool) 1, I and U 1, 2, 4 or 8 (pcl::getFieldType's table).
  void checkTypesAndSizes() const {
    for (std::size_t i = 0; i < header_.fields.size(); ++i) {
      const char type = header_.types[i];
      const unsigned size = header_.sizes[i];
      const char* takes = type == 'F' ? (size == 4 || size == 8 ? nullptr : "4 or 8")
                          : type == 'B' ? (size == 1 ? nullptr : "1")
                                        : nullptr;
      if (takes)
        fail(name_, atLine(seen_[TYPE] ? line_ : size_line_) + "field '" + header_.fields[i] + "' has TYPE " + type +
                        " and SIZE " + std::to_string(size) + " (" + type + " takes SIZE " + takes + ")" +
                        (seen_[TYPE] ? "" : "; without a TYPE line every field is F"));
    }
  }

  void takeCounts() {
    expectOnePerField();
    for (std::size_t i = 0; i < header_.fields.size(); ++i) {
      std::uint32_t count = 0;
      if (parseNumber(words_[i + 1], count) != NumberStatus::ok || count == 0)
        failField(i, "expected a whole number from 1");
      header_.counts[i] = count;
    }
  }

  void takeViewpoint() {
    expectValues(words_.size() - 1, 7, ": tx ty tz qw qx qy qz");
    for (auto it = words_.begin() + 1; it != words_.end(); ++it) {
      float value = 0;
      if (parseNumber(*it, value) != NumberStatus::ok || !std::isfinite(value))
        failHere("VIEWPOINT value " + quoted(*it) + " is not a finite number");
    }
    header_.viewpoint = joined(words_.begin() + 1, words_.end());
  }

  void takePoints() {
    header_.points = wholeNumber("POINTS");
    if (seen_[HEIGHT] && !seen_[WIDTH]) failHere("the header has a HEIGHT but no WIDTH");
    if (!seen_[WIDTH]) header_.width = header_.points;  // older files: an unorganised cloud of POINTS points
    const std::uint64_t grid = std::uint64_t{header_.width} * header_.height;
    if (grid != header_.points)
      failHere("POINTS is " + std::to_string(header_.points) + ", but WIDTH x HEIGHT (" + std::to_string(header_.width) +
               " x " + std::to_string(header_.height) + ") is " + std::to_string(grid));
    if (!seen_[TYPE]) checkTypesAndSizes();
    const std::uint64_t point_bytes = header_.pointBytes();
    if (point_bytes > kMaxPointBytes) failHere("the header describes points of more than 16 MiB each (corrupt file)");
    if (point_bytes * header_.points > kMaxPCDBytes)
      failHere("the header claims " + std::to_string(header_.points) + " points of " + std::to_string(point_bytes) +
               " bytes, more than the 4 GiB an input may hold");
  }

  void takeData() {
    if (!seen_[POINTS]) failHere("no POINTS line before DATA");
    expectValues(words_.size() - 1, 1, "");
    const std::string kind(words_[1]);
    if (kind != "ascii" && kind != "binary" && kind != "binary_compressed")
      failHere("unknown DATA " + quoted(kind) + " (expected ascii, binary or binary_compressed)");
    header_.data = parseEncoding(kind);
    for (const char* axis : {"x", "y", "z"}) {
      const auto it = std::find(header_.fields.begin(), header_.fields.end(), axis);
      if (it == header_.fields.end()) fail(name_, std::string("has no '") + axis + "' field (x, y and z are required)");
      const std::size_t i = static_cast<std::size_t>(it - header_.fields.begin());
      if (header_.types[i] != 'F' || header_.sizes[i] != 4 || header_.counts[i] != 1)
        fail(name_, std::string("field '") + axis + "' must be a single 4-byte float (TYPE F, SIZE 4, COUNT 1)");
    }
  }

  const std::string& name_;
  PCDHeader header_;
  Words words_;
  std::size_t line_ = 0;
  std::size_t size_line_ = 0;
  int last_ = -1;  // the last keyword taken
  bool seen_[kKeywords] = {};
};

// Reads and checks the header up to and including its DATA line, one line at a time: the first bad line stops the
// reading (an input that is not PCD is refused at its first line), and no more than kMaxPCDHeaderBytes are read.
PCDHeader readHeader(std::istream& in, const std::string& name) {
  HeaderParser parser(name);
  std::string line;
  std::size_t bytes = 0;
  for (char c; in.get(c);) {
    if (++bytes > kMaxPCDHeaderBytes)
      fail(name, "the header is longer than 1 MiB without a DATA line (not a PCD file?)");
    if (c != '\n') {
      line += c;
      // A first word longer than any keyword is no header line: refuse it now, not after 1 MiB without a newline.
      if (line.size() == kLongestKeyword + 1 && line[0] != '#' && line.find_first_of(" \t\r") == std::string::npos)
        parser.take(line);
      continue;
    }
    if (parser.take(line)) return parser.finish(bytes);
    line.clear();
  }
  if (in.bad()) fail(name, "read error");
  if (bytes == 0) fail(name, "is empty");
  parser.take(line);  // the last line has no newline; a DATA line there ends the header all the same
  return parser.finish(bytes);
}

// ---- The body ----

// PCL's PCLPointCloud2 writers pad a binary file with zero bytes up to the next memory page (pcl_convert_pcd_ascii_binary
// writes 4144 bytes for a 4-point cloud): zeros after the body are accepted, up to the largest page size in use.
constexpr std::size_t kMaxPadding = std::size_t{64} << 10;

// LZF expands a block at most ~100 times: a compressed block that claims more is corrupt (and must not be allocated).
std::uint64_t decodableBytes(std::uint64_t compressed) { return 128 * compressed + (std::uint64_t{1} << 20); }

bool looksLikeHeaderLine(std::string_view text) {
  Words words;
  splitWords(text.substr(0, text.find('\n')), words);
  return !words.empty() && (words[0][0] == '#' || keywordOf(words[0]) >= 0);
}

// Digits, signs, points, exponents, nan/inf, whitespace: ASCII values where binary was announced.
bool looksLikeAsciiText(std::string_view body) {
  constexpr std::size_t kInspected = 4096;
  body = body.substr(0, kInspected);
  return !body.empty() && body.find_first_not_of("0123456789+-.eEnaNAifIF \t\r\n") == std::string_view::npos;
}

// Whatever follows the body: PCL's zero padding is fine, anything else is refused, naming what it looks like.
void checkAfterBody(std::string_view rest, std::size_t offset, const std::string& what, std::string_view body,
                    const std::string& name) {
  if (rest.size() <= kMaxPadding && rest.find_first_not_of('\0') == std::string_view::npos) return;
  if (looksLikeHeaderLine(rest))
    fail(name, atByte(offset) + "a second cloud starts here (concatenated inputs?): an input holds one cloud");
  fail(name, atByte(offset) + "unexpected data after the " + what +
                 (looksLikeAsciiText(body) ? "; the body looks like ASCII text: should the header say DATA ascii?"
                                                 : ""));
}

void checkBinaryBody(const PCDHeader& header, std::string_view body, const std::string& name) {
  const std::uint64_t expected = header.bodyBytes();
  if (body.size() < expected)
    fail(name, atByte(header.bytes) + "the binary body has " + std::to_string(body.size()) + " bytes, " +
                   header.claim() + " need " + std::to_string(expected) + " (truncated file?)" +
                   (looksLikeAsciiText(body) ? "; the body looks like ASCII text: should the header say DATA ascii?"
                                             : ""));
  checkAfterBody(body.substr(expected), header.bytes + expected, "binary body (" + header.claim() + " end here)",
                 body, name);
}

void checkCompressedBlock(const PCDHeader& header, std::string_view body, const std::string& name) {
  // The block: compressed size (4 bytes), uncompressed size (4 bytes), then the LZF data. PCL trusts both sizes.
  constexpr std::size_t kSizes = 8;
  if (body.size() < kSizes)
    fail(name, atByte(header.bytes) + "the compressed block's two sizes (8 bytes) are missing (truncated file?)");
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, body.data(), 4);
  std::memcpy(&uncompressed, body.data() + 4, 4);
  if (uncompressed != header.bodyBytes())
    fail(name, atByte(header.bytes + 4) + "the compressed block holds " + std::to_string(uncompressed) + " bytes, " +
                   header.claim() + " need " + std::to_string(header.bodyBytes()));
  if (body.size() - kSizes < compressed)
    fail(name, atByte(header.bytes) + "the compressed block says " + std::to_string(compressed) +
                   " bytes follow, the input has " + std::to_string(body.size() - kSizes) + " (truncated file?)");
  if (uncompressed > decodableBytes(compressed))
    fail(name, atByte(header.bytes) + "a compressed block of " + std::to_string(compressed) + " bytes cannot hold " +
                   std::to_string(uncompressed) + " (corrupt file)");
  checkAfterBody(body.substr(kSizes + compressed), header.bytes + kSizes + compressed, "compressed block", body, name);
}

// Before PCL allocates POINTS x point bytes for an ASCII body: each value takes at least two bytes (a character and a
// separator). A body somewhat short is left to the row parser, which names the line where the points run out.
void checkAsciiClaim(const PCDHeader& header, std::string_view body, const std::string& name) {
  constexpr std::uint64_t kSlack = std::uint64_t{1} << 20;
  const std::uint64_t least = 2 * std::uint64_t{header.points} * header.valuesPerPoint();
  if (least > body.size() + kSlack)
    fail(name, "the header claims " + std::to_string(header.points) +
                   " points, far more than the input holds (truncated or corrupt file)");
  if (header.bytes + body.size() > kMaxPCDBytes) fail(name, "is larger than the 4 GiB an input may hold");
}

// The ASCII body, one point per line, each value parsed for its field's type (PCL's readBodyASCII turns a bad token
// into 0 and skips a short row with a warning, and gives no line numbers).
void parseAsciiBody(const PCDHeader& header, std::string_view body, const std::string& name,
                    pcl::PCLPointCloud2& cloud) {
  const std::size_t points = header.points;
  const std::size_t values = header.valuesPerPoint();
  std::size_t line = header.lines, point = 0;
  bool finite = true;
  Words words;
  for (std::size_t begin = 0; begin < body.size();) {
    const std::size_t end = std::min(body.find('\n', begin), body.size());
    const std::string_view text = body.substr(begin, end - begin);
    begin = end + 1;
    ++line;
    splitWords(text, words);
    if (words.empty()) continue;  // blank lines, as PCL reads them
    if (point == points)
      fail(name, atLine(line) + (looksLikeHeaderLine(text)
                                     ? "a second cloud starts here (concatenated inputs?): an input holds one cloud"
                                     : "more points than the header's POINTS " + std::to_string(points)));
    if (words.size() != values)
      fail(name, atLine(line) + "expected " + std::to_string(values) + " values (" + header.columns() + "), found " +
                     std::to_string(words.size()));
    std::uint8_t* row = cloud.data.data() + point * cloud.point_step;
    std::size_t word = 0;
    for (const auto& field : cloud.fields) {
      const std::size_t size = pcl::getFieldSize(field.datatype);
      for (std::uint32_t element = 0; element < field.count; ++element, ++word) {
        const NumberStatus status =
            storeValue(words[word], field.datatype, row + field.offset + element * size, finite);
        if (status == NumberStatus::not_a_number)
          fail(name, atLine(line) + quoted(words[word]) + " is not a " +
                         (field.datatype == pcl::PCLPointField::FLOAT32 || field.datatype == pcl::PCLPointField::FLOAT64
                              ? "number"
                              : "whole number") +
                         " (field '" + field.name + "')");
        if (status == NumberStatus::out_of_range)
          fail(name, atLine(line) + quoted(words[word]) + " is out of range for field '" + field.name + "' (" +
                         typeText(field.datatype) + ")");
      }
    }
    ++point;
  }
  if (point < points)
    fail(name, atLine(line + 1) + "the input ends after " + std::to_string(point) + " of the header's " +
                   std::to_string(points) + " points (truncated file?)");
  cloud.is_dense = finite;
}

// Decodes a body whose header was checked; PCL lays out the fields and decodes binary and LZF data.
void parseBody(const PCDHeader& header, std::string_view body, const std::string& name, pcl::PCLPointCloud2& cloud) {
  switch (header.data) {  // first what can be checked without allocating the cloud
    case PCDEncoding::ascii: checkAsciiClaim(header, body, name); break;
    case PCDEncoding::binary: checkBinaryBody(header, body, name); break;
    case PCDEncoding::binary_compressed: checkCompressedBlock(header, body, name); break;
  }
  cloud = pcl::PCLPointCloud2();
  int pcd_version = 0, data_type = 0;
  unsigned int data_idx = 0;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  try {
    // PCL prints a warning ("No points to read") for an empty cloud, and its console level is process-wide (the
    // application's, not ours to change): PCL lays out the fields of a one-point cloud instead, emptied after.
    PCDHeader layout = header;
    if (layout.points == 0) layout.points = layout.width = layout.height = 1;
    std::istringstream pcl_header(layout.forPCL());
    pcl::PCDReader reader;
    if (reader.readHeader(pcl_header, cloud, origin, orientation, pcd_version, data_type, data_idx) < 0 ||
        cloud.data.size() != layout.bodyBytes())
      fail(name, "PCL refuses the header");  // not expected: everything PCL checks was checked above
    if (header.points == 0) {
      cloud.width = header.width;
      cloud.height = header.height;
      cloud.data.clear();
    }
    if (header.data == PCDEncoding::ascii) {
      parseAsciiBody(header, body, name, cloud);
    } else if (header.points > 0) {
      const auto* map = reinterpret_cast<const unsigned char*>(body.data());
      if (reader.readBodyBinary(map, cloud, pcd_version, header.data == PCDEncoding::binary_compressed, 0) < 0)
        fail(name, atByte(header.bytes + 8) + "the compressed data is corrupt (LZF decoding failed)");
    }
  } catch (const std::bad_alloc&) {
    fail(name, "the header claims more data than memory holds");
  } catch (const std::length_error&) {
    fail(name, "the header claims more data than memory holds");
  }
  cloud.row_step = cloud.width * cloud.point_step;
}

// Reads at most `limit` more bytes of `in` onto `body`, in chunks (so that a claim is never allocated before the
// bytes arrive).
void readAtMost(std::istream& in, std::string& body, std::uint64_t limit, const std::string& name) {
  constexpr std::size_t kChunk = std::size_t{1} << 16;
  while (limit > 0 && in) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(kChunk, limit));
    const std::size_t old = body.size();
    body.resize(old + want);
    in.read(&body[old], static_cast<std::streamsize>(want));
    const auto got = static_cast<std::size_t>(in.gcount());
    body.resize(old + got);
    limit -= got;
  }
  if (in.bad()) fail(name, "read error");
}

// The body from a stream: as much as the header says, and a little more to tell what follows it.
std::string readBody(std::istream& in, const PCDHeader& header, const std::string& name) {
  std::string body;
  switch (header.data) {
    case PCDEncoding::ascii:
      readAtMost(in, body, kMaxPCDBytes - header.bytes + 1, name);
      break;
    case PCDEncoding::binary:
      readAtMost(in, body, header.bodyBytes() + kMaxPadding + 1, name);
      break;
    case PCDEncoding::binary_compressed: {
      readAtMost(in, body, 8, name);
      std::uint32_t compressed = 0;
      if (body.size() == 8) std::memcpy(&compressed, body.data(), 4);
      readAtMost(in, body, std::uint64_t{compressed} + kMaxPadding + 1, name);
      break;
    }
  }
  return body;
}

// A read-only std::streambuf over bytes in memory, so that parsePCD reads them as a stream without copying.
class MemoryBuffer : public std::streambuf {
 public:
  explicit MemoryBuffer(const std::string& bytes) {
    char* begin = const_cast<char*>(bytes.data());  // never written: a get area only
    setg(begin, begin, begin + bytes.size());
  }
};

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& cloud, const std::string& field_name) {
  for (const auto& f : cloud.fields)
    if (f.name == field_name) return &f;
  return nullptr;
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
  MemoryBuffer buffer(bytes);
  std::istream in(&buffer);
  const PCDHeader header = readHeader(in, name);
  parseBody(header, std::string_view(bytes).substr(header.bytes), name, cloud);
}

void readPCD(std::istream& in, const std::string& name, pcl::PCLPointCloud2& cloud) {
  const PCDHeader header = readHeader(in, name);
  parseBody(header, readBody(in, header, name), name, cloud);
}

void readPCD(const std::string& source, pcl::PCLPointCloud2& cloud) {
  const std::string name = displayName(source);
  if (isStdStream(source)) return readPCD(std::cin, name, cloud);
  std::ifstream file(source, std::ios::binary);
  if (!file) fail(name, std::string("cannot open (") + std::strerror(errno) + ")");
  readPCD(file, name, cloud);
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

void writeAscii(std::ostream& os, const pcl::PCLPointCloud2& cloud) {
  // PCL has no stream writer for ASCII: PCL's own writer fills an anonymous in-memory file (nothing on disk, even if
  // the process is killed), which is copied to `os`. One ASCII formatting, PCL's.
  writeThroughFileName(os, [&](const std::string& path) {
    pcl::PCDWriter writer;
    int rc = -1;
    try {
      rc = writer.writeASCII(path, cloud, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), 8);
    } catch (const std::exception&) {  // pcl::IOException when it cannot open the file
    }
    if (rc != 0) throw OutputError("PCL could not encode the cloud as ASCII PCD");
  });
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
  writeFileAtomically(destination, [&](std::ostream& os) { writePCD(os, cloud, encoding); });
}

void writePCD(std::ostream& os, const pcl::PCLPointCloud2& cloud, const pcl::Indices& indices,
              PCDEncoding encoding) {
  pcl::PCLPointCloud2 part;
  pcl::copyPointCloud(cloud, indices, part);
  writePCD(os, part, encoding);
}

void writePCD(const std::string& destination, const pcl::PCLPointCloud2& cloud, const pcl::Indices& indices,
              PCDEncoding encoding) {
  writeFileAtomically(destination, [&](std::ostream& os) { writePCD(os, cloud, indices, encoding); });
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  OutputFiles outputs;
  const auto output = outputs.add(path, path);
  outputs.write(output, writer);
  outputs.commit();
}

void writeFileAtomicallyByName(const std::string& path, const std::function<void(const std::string&)>& writer) {
  writeFileAtomically(path, [&](std::ostream& os) { writeThroughFileName(os, writer); });
}

}  // namespace io
}  // namespace pcl_haptic
