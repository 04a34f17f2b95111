// The fit tools' one way to report a FitQuality verdict: a warning line per reason on stderr, and the JSON field
// "quality": {"ok": bool, "reasons": [sentence, ...]} (docs/formats.md).
#pragma once

#include "tool.h"

#include "pcl_haptic/fitting/fit_quality.h"

#include <nlohmann/json.hpp>

namespace pcl_haptic {
namespace tools {

inline nlohmann::json reportQuality(const Tool& tool, const FitQuality& quality) {
  for (const auto& reason : quality.reasons) tool.warn("fit not to be trusted: " + reason);
  return {{"ok", quality.ok}, {"reasons", quality.reasons}};
}

}  // namespace tools
}  // namespace pcl_haptic
