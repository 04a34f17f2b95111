/*
 * The exceptions of pcl_haptic: one base, so that a caller can catch "anything this library refused" in one place,
 * and one class per kind of refusal, so that a caller can tell bad input files from impossible fits.
 *
 *   Exception                    (std::runtime_error)
 *   +- io::InputError            a cloud or file that cannot be read (io/pcd_stream.h)
 *   +- io::OutputError           a destination that cannot be written (io/pcd_stream.h)
 *   +- FitError                  a point set that cannot be fitted (too few points, degenerate, non-finite)
 *      +- PlaneFitError          PlaneFitter
 *      +- ContourFitError        fitCircle / fitPolygon / fitGrid
 *      +- SuperquadricFitError   SuperquadricFitter / fitSuperquadric
 *
 * Invalid parameters (a negative threshold, a resolution out of range) are programming errors, not data errors:
 * they throw std::invalid_argument, as the standard library does. what() always says what was wrong, and for input
 * data which input (file name, or "<stdin>").
 */
#pragma once

#include <stdexcept>

namespace pcl_haptic {

/// Base of every exception pcl_haptic throws for bad data (not for bad parameters: std::invalid_argument).
class Exception : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A point set that cannot be fitted; what() says why. The fitters throw one of the subclasses below.
class FitError : public Exception {
 public:
  using Exception::Exception;
};

/// A plane cannot be fitted (fewer than 3 points, non-finite, collinear, too few RANSAC inliers).
class PlaneFitError : public FitError {
 public:
  using FitError::FitError;
};

/// A contour cannot be fitted (too few points, shape not found or not covered by points).
class ContourFitError : public FitError {
 public:
  using FitError::FitError;
};

/// A superquadric cannot be fitted (too few points, collinear or coplanar, non-finite).
class SuperquadricFitError : public FitError {
 public:
  using FitError::FitError;
};

}  // namespace pcl_haptic
