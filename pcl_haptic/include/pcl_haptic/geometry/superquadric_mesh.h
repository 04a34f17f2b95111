/*
 * A triangle mesh of a superquadric's surface, for display (pcl_viewer opens it as legacy VTK) and for checks.
 *
 * Built on the same cube parameterisation as the sampler (superquadric_sampling.h): each face of the cube
 * [-1, 1]^3 is cut into resolution x resolution squares, every vertex is pushed along its ray onto the surface,
 * tapered and posed. So there are no poles and no seam: the closed mesh has 6 r^2 + 2 vertices, each stored once,
 * and 12 r^2 triangles, each edge shared by exactly two of them, all counter-clockwise seen from outside
 * (outward normals). Vertices lie exactly on the surface (F = 1 up to float rounding); for box-like shapes the
 * flat faces get flat quads instead of the slivers an (eta, omega) grid produces.
 *
 * half = true keeps the representative half omega in [-pi, 0], i.e. canonical y <= 0 (a bowl for display): the
 * triangles of that half (the cut at y = 0 runs along grid lines, the resolution is rounded up to even), with unused
 * vertices dropped; its boundary edges lie in the model's x-z plane.
 */
#pragma once

#include "pcl_haptic/geometry/superquadric.h"

#include <pcl/PolygonMesh.h>

namespace pcl_haptic {

struct SuperquadricMeshOptions {
  int resolution = 64;  ///< squares along each cube-face edge, in [1, 1024]
  bool half = false;    ///< half: omega in [-pi, 0] only (bowl display)
};

/// The mesh in the cloud frame; cloud fields x y z (float). Throws std::invalid_argument for an invalid
/// superquadric or a resolution outside [1, 1024].
pcl::PolygonMesh makeSuperquadricMesh(const Superquadric& sq, const SuperquadricMeshOptions& options = {});

}  // namespace pcl_haptic
