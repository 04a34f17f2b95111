# The one library target: the algorithms (pcl_haptic/src) and the I/O layer (io/src).
# Each area lists its own sources so that parallel work touches separate lines.
set(PCL_HAPTIC_IO_SOURCES
  ${PROJECT_SOURCE_DIR}/io/src/pcd_stream.cpp
  ${PROJECT_SOURCE_DIR}/io/src/json_output.cpp
  ${PROJECT_SOURCE_DIR}/io/src/mesh_output.cpp
  ${PROJECT_SOURCE_DIR}/io/src/output_files.cpp
)
set(PCL_HAPTIC_GEOMETRY_SOURCES
  src/geometry/superquadric.cpp
  src/geometry/cube_grid.cpp
  src/geometry/superquadric_sampling.cpp
  src/geometry/synthetic_cloud.cpp
  src/geometry/surface_distance.cpp
  src/geometry/superquadric_mesh.cpp
  src/geometry/contour_sampler.cpp
)
set(PCL_HAPTIC_FITTING_SOURCES
  src/fitting/plane_fit.cpp
  src/fitting/plane_fit_clouds.cpp
  src/fitting/contour_fit_lines.cpp
  src/fitting/contour_fit_circle.cpp
  src/fitting/contour_fit_polygon.cpp
  src/fitting/contour_fit_polygon_likelihood.cpp
  src/fitting/contour_fit_grid.cpp
  src/fitting/superquadric_refiner.cpp
  src/fitting/superquadric_fit.cpp
  src/fitting/superquadric_fitter.cpp
  src/fitting/fit_quality.cpp
)
set(PCL_HAPTIC_SAC_SOURCES
  src/sample_consensus/sac_model_superquadric.cpp
)

configure_file(include/pcl_haptic/version.h.in ${PROJECT_BINARY_DIR}/include/pcl_haptic/version.h @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/pcl_haptic/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pcl_haptic)

add_library(pcl_haptic
  ${PCL_HAPTIC_IO_SOURCES}
  ${PCL_HAPTIC_GEOMETRY_SOURCES}
  ${PCL_HAPTIC_FITTING_SOURCES}
  ${PCL_HAPTIC_SAC_SOURCES}
)
add_library(pcl_haptic::pcl_haptic ALIAS pcl_haptic)
target_compile_features(pcl_haptic PUBLIC cxx_std_17)
target_compile_options(pcl_haptic PRIVATE ${PCL_HAPTIC_WARNINGS})
target_include_directories(pcl_haptic
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/io/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# PCL 1.13 exports plain targets (pcl_common, ...) and a PCL_INCLUDE_DIRS list.
target_include_directories(pcl_haptic SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(pcl_haptic PUBLIC ${PCL_DEFINITIONS})
target_link_libraries(pcl_haptic
  PUBLIC pcl_common pcl_io pcl_filters pcl_sample_consensus pcl_search pcl_kdtree pcl_features
         pcl_segmentation Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Ceres::ceres)
set_target_properties(pcl_haptic PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
