#include "tool.h"

#include "pcl_haptic/io/output_files.h"
#include "pcl_haptic/io/pcd_stream.h"
#include "pcl_haptic/version.h"

#include <pcl/console/print.h>

#include <exception>
#include <iostream>
#include <unistd.h>

namespace pcl_haptic {
namespace tools {

const CLI::Validator kExistingFileOrStdin(
    [](std::string& value) -> std::string {
      if (value == "-") return {};
      return CLI::ExistingFile(value);
    },
    "FILE|-");

const CLI::Validator kOutputFileOrStdout(
    [](std::string& value) -> std::string { return value.empty() ? "an output file name must not be empty" : ""; },
    "FILE|-");

Tool::Tool(std::string name, std::string purpose, std::string example)
    : name_(std::move(name)), app_(std::move(purpose), name_) {
  app_.footer("Example:\n  " + example + "\n\nExit status: 0 success, 1 runtime failure, 2 bad options.");
  app_.option_defaults()->always_capture_default();
  app_.set_version_flag("--version", std::string(PCL_HAPTIC_VERSION_STRING));
  app_.add_flag("-q,--quiet", quiet_, "Print nothing on stderr but warnings and errors");
  app_.add_flag("-v,--verbose", verbose_, "Print details of each step on stderr");
}

void Tool::addSeedOption() {
  app_.add_option("--seed", seed_, "Random seed: the same seed and input give the same output");
}

int Tool::run(int argc, char** argv, const std::function<void()>& body) {
  io::reserveStandardDescriptors();  // before anything opens a file: a closed stdout must not become an output
  // INFO and DEBUG from PCL go to stdout, which may carry our payload: keep PCL to warnings and errors (stderr).
  pcl::console::setVerbosityLevel(pcl::console::L_WARN);
  const auto printed = [&](int code) {  // --help and --version are outputs too: checked like the others
    try {
      io::checkStandardOutput();
    } catch (const std::exception& e) {
      std::cerr << name_ << ": error: " << e.what() << "\n";
      return 1;
    }
    return code;
  };
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return printed(app_.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return printed(app_.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return printed(app_.exit(e));
  } catch (const CLI::ParseError& e) {
    std::cerr << name_ << ": " << e.what() << "\n" << "Run '" << name_ << " --help' for the options.\n";
    return 2;
  }
  if (quiet_) pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  const auto usage = [&](const std::exception& e) {
    std::cerr << name_ << ": " << e.what() << "\n" << "Run '" << name_ << " --help' for the options.\n";
    return 2;
  };
  try {
    body();
    io::checkStandardOutput();  // a result that did not reach stdout is a failure, not a success
  } catch (const CLI::Error& e) {  // option combinations checked after parsing are usage errors too
    return usage(e);
  } catch (const io::OutputConflictError& e) {  // two outputs on one file: a contradiction in the options
    return usage(e);
  } catch (const std::exception& e) {
    std::cerr << name_ << ": error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

void Tool::info(const std::string& message) const {
  if (!quiet_) std::cerr << name_ << ": " << message << "\n";
}

void Tool::debug(const std::string& message) const {
  if (verbose_ && !quiet_) std::cerr << name_ << ": " << message << "\n";
}

void Tool::warn(const std::string& message) const { std::cerr << name_ << ": warning: " << message << "\n"; }

bool Tool::showProgress() const { return !quiet_ && ::isatty(STDERR_FILENO); }

}  // namespace tools
}  // namespace pcl_haptic
