/*
 * What every pcd_* command shares: option parsing (CLI11), the exit-code contract, and stderr logging.
 *
 *   exit 0  success
 *   exit 1  runtime failure (bad input file, impossible fit, unwritable output) -- one message on stderr
 *   exit 2  unknown or malformed options
 *
 * Tools never print to stdout except their payload (a cloud, or one JSON object); PCL's own console output,
 * which defaults to stdout for INFO/DEBUG, is limited to warnings and errors, which PCL sends to stderr.
 */
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <string>

namespace pcl_haptic {
namespace tools {

class Tool {
 public:
  /// `purpose` is the one-line description; `example` a pipeline shown at the end of --help.
  Tool(std::string name, std::string purpose, std::string example);

  CLI::App& app() { return app_; }
  const std::string& name() const { return name_; }

  /// Adds --seed (for tools that use randomness); the value is in seed().
  void addSeedOption();
  std::uint32_t seed() const { return seed_; }

  /// Parses argv, then runs `body`. Returns the process exit code (0, 1 or 2, see above). `body` reports an invalid
  /// combination of options by throwing usageError(); any other exception is a runtime failure.
  int run(int argc, char** argv, const std::function<void()>& body);

  /// Diagnostics on stderr: info is silenced by --quiet, debug needs --verbose.
  void info(const std::string& message) const;
  void debug(const std::string& message) const;
  void warn(const std::string& message) const;
  bool verbose() const { return verbose_; }
  /// Progress lines only make sense for a person watching: only when stderr is a terminal.
  bool showProgress() const;

 private:
  std::string name_;
  CLI::App app_;
  bool quiet_ = false;
  bool verbose_ = false;
  std::uint32_t seed_ = 1;
};

/// The exception for option combinations that CLI11 cannot check by itself (exit 2).
inline CLI::ValidationError usageError(const std::string& option, const std::string& problem) {
  return CLI::ValidationError(option, problem);
}

/// Validator for "-" or a path that must exist (for INPUT arguments).
extern const CLI::Validator kExistingFileOrStdin;

/// Validator for output names: "-" or a non-empty path (whether it can be written is io::OutputFiles' check).
extern const CLI::Validator kOutputFileOrStdout;

}  // namespace tools
}  // namespace pcl_haptic
