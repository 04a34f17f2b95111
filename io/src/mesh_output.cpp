#include "pcl_haptic/io/mesh_output.h"

#include "pcl_haptic/io/output_files.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <pcl/io/ply_io.h>
#include <pcl/io/vtk_io.h>

#include <algorithm>
#include <cctype>

namespace pcl_haptic {
namespace io {

namespace {

std::string lowerExtension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

bool isMeshFileName(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".vtk" || ext == ".ply";
}

MeshFormat meshFormat(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".vtk") return MeshFormat::vtk;
  if (ext == ".ply") return MeshFormat::ply;
  throw OutputError(path + ": unknown mesh format (use a .vtk or .ply file name)");
}

void writeMesh(std::ostream& os, const pcl::PolygonMesh& mesh, MeshFormat format) {
  if (mesh.cloud.width * mesh.cloud.height == 0 || mesh.polygons.empty()) throw OutputError("the mesh is empty");
  // PCL's mesh writers only take a file name and do not check their writes (saveVTKFile returns 0 on a full disk):
  // they write to an in-memory file, and the copy into `os` is what can fail, visibly.
  writeThroughFileName(os, [&](const std::string& file) {
    const int rc = format == MeshFormat::vtk ? pcl::io::saveVTKFile(file, mesh, kVtkPrecision)
                                             : pcl::io::savePLYFileBinary(file, mesh);
    if (rc != 0) throw OutputError("PCL could not encode the mesh");
  });
}

void writeMesh(const std::string& path, const pcl::PolygonMesh& mesh) {
  const MeshFormat format = meshFormat(path);
  if (mesh.cloud.width * mesh.cloud.height == 0 || mesh.polygons.empty())
    throw OutputError(path + ": the mesh is empty");
  writeFileAtomically(path, [&](std::ostream& os) { writeMesh(os, mesh, format); });
}

}  // namespace io
}  // namespace pcl_haptic
