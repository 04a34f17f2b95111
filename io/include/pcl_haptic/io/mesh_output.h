/*
 * Polygon meshes to files, by extension: legacy VTK (.vtk, ASCII, what pcl_viewer 1.13 opens) or binary PLY (.ply,
 * for other viewers; pcl_viewer refuses PLY). Written atomically like every output of the toolkit.
 */
#pragma once

#include <pcl/PolygonMesh.h>

#include <iosfwd>
#include <string>

namespace pcl_haptic {
namespace io {

/// Coordinates in .vtk files are written with this many significant digits (PCL's default, 5, rounds a 1 m object
/// to 0.1 mm).
constexpr unsigned kVtkPrecision = 9;

/// True for names writeMesh accepts (ending in .vtk or .ply, case-insensitive): lets tools reject a bad name as a
/// usage error before doing any work.
bool isMeshFileName(const std::string& path);

enum class MeshFormat { vtk, ply };

/// The format a file name asks for (.vtk or .ply, case-insensitive); throws OutputError naming `path` otherwise.
MeshFormat meshFormat(const std::string& path);

/// Serialises `mesh` into `os` with PCL's writer for `format` (VTK ASCII with kVtkPrecision digits, binary PLY).
/// Throws OutputError for an empty mesh or when PCL refuses it; write errors are left in `os`'s state.
void writeMesh(std::ostream& os, const pcl::PolygonMesh& mesh, MeshFormat format);

/// Writes `mesh` to `path` (.vtk or .ply, case-insensitive) through a temporary file renamed onto `path`.
/// Throws OutputError (naming the path) for another extension, an empty mesh or a failed write.
void writeMesh(const std::string& path, const pcl::PolygonMesh& mesh);

}  // namespace io
}  // namespace pcl_haptic
