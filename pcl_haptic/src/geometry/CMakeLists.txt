# Superquadrics and contours: the shape functions, sampling, meshing, distances, synthetic clouds.
pcl_haptic_add_module(geometry
  SOURCES
    superquadric.cpp
    cube_grid.cpp
    superquadric_sampling.cpp
    synthetic_cloud.cpp
    surface_distance.cpp
    superquadric_mesh.cpp
    contour_sampler.cpp
  PUBLIC pcl_common Eigen3::Eigen             # pcl/point_cloud.h, pcl/PolygonMesh.h, Eigen in the headers
  PRIVATE pcl_kdtree)                         # surface_distance.cpp: KdTreeFLANN
