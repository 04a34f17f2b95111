# PCD through files and pipes, JSON results, mesh files.
pcl_haptic_add_module(io
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/pcd_stream.cpp
    src/json_output.cpp
    src/mesh_output.cpp
    src/output_files.cpp
  # json_output.h writes geometry's Superquadric with nlohmann::json; pcd_stream.h converts pcl::PointCloud<T>.
  PUBLIC pcl_haptic::geometry pcl_common nlohmann_json::nlohmann_json
  PRIVATE pcl_io)                             # PCD, PLY and VTK readers and writers
