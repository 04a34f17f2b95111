// Internal to the fits (not installed): the robust noise estimate the superquadric and polygon fits share.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace pcl_haptic {
namespace detail {

/// 1.4826 x the median of |r|: the standard deviation of Gaussian residuals, unmoved by a minority of outliers.
/// The median of an even count is the upper middle element. 0 for no residuals.
inline double robustSigma(const std::vector<double>& residuals) {
  if (residuals.empty()) return 0.0;
  std::vector<double> a(residuals.size());
  for (std::size_t i = 0; i < residuals.size(); ++i) a[i] = std::abs(residuals[i]);
  const auto middle = a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2);
  std::nth_element(a.begin(), middle, a.end());
  return 1.4826 * *middle;
}

}  // namespace detail
}  // namespace pcl_haptic
