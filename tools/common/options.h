/*
 * The option vocabulary every pcd_* command shares: validators for numbers (each one refuses NaN and infinity and
 * prints its bounds readably, the way --help shows them), comma-separated vectors that take exactly one
 * command-line word, the limits on sizes that would allocate absurdly, and the --json rule.
 *
 * CLI11's own PositiveNumber / NonNegativeNumber / Range accept "nan" (every comparison with NaN is false) and
 * print DBL_MAX with 309 digits; a tool uses these instead.
 */
#pragma once

#include <CLI/CLI.hpp>

#include "pcl_haptic/io/output_files.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace pcl_haptic {
namespace tools {

class Tool;

/// A number for a message or --help: 6 significant digits, "1e+06" rather than a row of zeros.
std::string readable(double value);

/// Whether an end of an interval belongs to it: [lo, hi] closed, (lo, hi) open.
enum class Bound { closed, open };

/// Any finite number (not NaN, not +-inf).
CLI::Validator finiteNumber();
/// A finite number in the interval between lo and hi, each end closed or open; shown as "[lo, hi)" and so on.
CLI::Validator inInterval(double lo, Bound lo_bound, double hi, Bound hi_bound);
/// A finite number >= lo (closed) or > lo (open); shown as ">= lo" / "> lo".
CLI::Validator atLeast(double lo, Bound bound = Bound::closed);
/// A finite number <= hi (closed) or < hi (open).
CLI::Validator atMost(double hi, Bound bound = Bound::closed);
/// A finite number > 0: lengths, scales.
CLI::Validator positive();
/// A finite number >= 0: noise levels, distances where 0 means "off" or "automatic".
CLI::Validator nonNegative();
/// A fraction in [0, 1].
CLI::Validator fraction();
/// An integer count in [lo, hi] (no NaN question, but readable bounds and a named upper limit).
CLI::Validator countInRange(long long lo, long long hi);

/// Lengths (metres) an option may give at most: beyond 1000 km a float coordinate resolves no better than 6 cm,
/// and a value like 1e40 overflows the PCD's 4-byte floats to inf. A larger number is a unit mistake.
constexpr double kMaxLength = 1e6;
/// A length option: finite, in (0, kMaxLength] (positive) or [0, kMaxLength] (where 0 means "off" or "automatic").
CLI::Validator positiveLength();
CLI::Validator nonNegativeLength();
/// A coordinate (a centre, a viewpoint): finite, in [-kMaxLength, kMaxLength].
CLI::Validator coordinate();

/// Points a tool generates at most (-n, --surface-points): 10 M points are about 0.5 GB while sampling, far beyond
/// any haptic session (hundreds to a few thousand contacts); more is a typo, not a request.
constexpr long long kMaxGeneratedPoints = 10'000'000;
/// Neighbours a k-NN filter averages over at most: PCL allocates k distances per query point.
constexpr long long kMaxNeighbours = 100'000;
/// Rows or columns of a grid at most: the sampler and the fit allocate per cell.
constexpr long long kMaxGridCells = 1'000;

/// Adds an option that takes `count` comma-separated numbers in one command-line word ("--center 0,0,0.5"), each
/// checked by `each`, so that a following positional argument is never taken as a fourth value. The current
/// contents of `values` are shown as the default; the option is only stored after every value passed.
CLI::Option* addVectorOption(CLI::App& app, const std::string& name, std::vector<double>& values, std::size_t count,
                             const std::string& description, const CLI::Validator& each = finiteNumber());
CLI::Option* addVectorOption(CLI::App& app, const std::string& name, std::vector<int>& values, std::size_t count,
                             const std::string& description, const CLI::Validator& each);

/*
 * The JSON result (docs/tools.md, "Standard output"): every tool builds one object; it goes to stdout when stdout
 * carries no cloud, or to FILE with --json FILE (then stdout carries nothing). When a cloud goes to stdout the JSON
 * is written only with --json FILE; `--json -` is then a second output on stdout, a usage error.
 */
class JsonResult {
 public:
  /// Adds --json FILE (with extra names, e.g. "--truth" for the samplers, given as "--json,--truth").
  JsonResult(CLI::App& app, const std::string& names = "--json");
  /// Registers the JSON's destination with the run's outputs, after the cloud outputs (it depends on whether one
  /// of them is stdout): --json FILE, else stdout when no cloud goes there, else nowhere.
  void add(io::OutputFiles& outputs);
  /// Writes `result` to the destination registered by add() (nothing if there is none).
  void write(io::OutputFiles& outputs, const nlohmann::json& result) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  io::OutputFiles::Id id_{0};
};

/// The envelope of a result from a tool that reads INPUT ("-" is reported as "<stdin>").
nlohmann::json makeResult(const Tool& tool, const std::string& input);
/// The envelope of a result from a generator: "input" is null (there is none).
nlohmann::json makeGeneratedResult(const Tool& tool);

}  // namespace tools
}  // namespace pcl_haptic
