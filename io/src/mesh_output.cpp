#include "pcl_haptic/io/mesh_output.h"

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

void writeMesh(const std::string& path, const pcl::PolygonMesh& mesh) {
  const std::string ext = lowerExtension(path);
  if (!isMeshFileName(path))
    throw OutputError(path + ": unknown mesh format (use a .vtk or .ply file name)");
  if (mesh.cloud.width * mesh.cloud.height == 0 || mesh.polygons.empty())
    throw OutputError(path + ": the mesh is empty");
  writeFileAtomicallyByName(path, [&](const std::string& tmp) {
    const int rc = ext == ".vtk" ? pcl::io::saveVTKFile(tmp, mesh, kVtkPrecision) : pcl::io::savePLYFileBinary(tmp, mesh);
    if (rc != 0) throw OutputError(path + ": cannot write the mesh");
  });
}

}  // namespace io
}  // namespace pcl_haptic
