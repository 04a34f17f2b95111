/*
 * -v/--verbose: one line per step of a tool (read, filter, fit, write, ...) with what it did and how long it took,
 * on stderr through Tool::debug, so that --verbose never changes stdout or any output file.
 *
 *   tools::Step step(tool, "read");
 *   io::readPCD(input, blob);
 *   step.done(name + ": " + std::to_string(n) + " points");   // "pcd_x: read: in.pcd: 300 points (0.41 ms)"
 */
#pragma once

#include "tool.h"

#include <chrono>
#include <cstdio>
#include <string>

namespace pcl_haptic {
namespace tools {

class Step {
 public:
  Step(const Tool& tool, std::string name)
      : tool_(tool), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}

  /// Prints "NAME: DETAILS (T ms)" with --verbose; the clock runs from construction.
  void done(const std::string& details) const {
    if (!tool_.verbose()) return;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
    char time[32];
    std::snprintf(time, sizeof time, "%.3g ms", ms);
    tool_.debug(name_ + ": " + details + " (" + time + ")");
  }

 private:
  const Tool& tool_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace tools
}  // namespace pcl_haptic
