/*
 * JSON results: one object per tool run, written to stdout when stdout carries no cloud.
 * The common envelope (`tool`, `version`, `input`, `units`) and each tool's fields are documented in
 * docs/formats.md; fields are only ever added, never renamed, within a major version.
 */
#pragma once

#include "pcl_haptic/geometry/superquadric.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>

namespace pcl_haptic {
namespace io {

/// Version of the JSON schema: bumped when a field changes meaning or disappears.
constexpr int kJsonSchemaVersion = 2;

/// The envelope every result starts with: {"tool", "version", "schema", "input", "units": "m"}.
nlohmann::json makeResult(const std::string& tool, const std::string& input);

/// Writes the object on one pretty-printed block followed by a newline, then flushes; throws OutputError if the
/// stream failed.
void writeJson(const nlohmann::json& result, std::ostream& os);

/// Eigen vectors and matrices as JSON arrays (matrices row-major, as nested arrays of rows).
template <typename Derived>
nlohmann::json toJson(const Eigen::MatrixBase<Derived>& m) {
  if (m.cols() == 1) {
    nlohmann::json out = nlohmann::json::array();
    for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(static_cast<double>(m(i, 0)));
    return out;
  }
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(static_cast<double>(m(r, c)));
    rows.push_back(row);
  }
  return rows;
}

/// A superquadric as the tools report it (the same fields for a fit and for a sampler's truth):
/// {"a", "epsilon", "taper", "center", "rotation" (3x3 row-major, columns = model axes in the cloud frame)}.
nlohmann::json superquadricToJson(const Superquadric& sq);

}  // namespace io
}  // namespace pcl_haptic
