/*
 * PCL's console verbosity is process-wide, so it belongs to the application: pcl_haptic's algorithms never change
 * it. Some of them run PCL's estimators on hypotheses that are expected to fail (a contour fit tries grid lines that
 * may not exist), and PCL logs each such failure as an error ("RANSAC found no model") although the fit then reports
 * what went wrong itself (ContourFitError). An application that wants only its own messages wraps the call:
 *
 *   {
 *     const pcl_haptic::ScopedPclVerbosity quiet(pcl::console::L_ALWAYS);
 *     grid = pcl_haptic::fitGrid(uv, rows, cols, options);
 *   }  // the previous level is back, also when fitGrid throws
 */
#pragma once

#include <pcl/console/print.h>

namespace pcl_haptic {

/// Sets PCL's console verbosity for the lifetime of the object, then restores the previous level.
class ScopedPclVerbosity {
 public:
  explicit ScopedPclVerbosity(pcl::console::VERBOSITY_LEVEL level) : previous_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(level);
  }
  ~ScopedPclVerbosity() { pcl::console::setVerbosityLevel(previous_); }
  ScopedPclVerbosity(const ScopedPclVerbosity&) = delete;
  ScopedPclVerbosity& operator=(const ScopedPclVerbosity&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

}  // namespace pcl_haptic
