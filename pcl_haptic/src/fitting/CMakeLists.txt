# Plane, contour and superquadric fits.
pcl_haptic_add_module(fitting
  SOURCES
    plane_fit.cpp
    plane_fit_clouds.cpp
    contour_fit_lines.cpp
    contour_fit_circle.cpp
    contour_fit_polygon.cpp
    contour_fit_polygon_likelihood.cpp
    contour_fit_grid.cpp
    superquadric_refiner.cpp
    superquadric_fit.cpp
    superquadric_fitter.cpp
    fit_quality.cpp
  PUBLIC pcl_haptic::geometry pcl_sample_consensus   # superquadric_fit.h; impl/plane_fit.hpp runs PCL's RANSAC
  PRIVATE pcl_search FLANN::FLANN Ceres::ceres)      # contour_fit_lines.cpp (PCL k-d tree compiled in); the refiner
# GCC 12 flags a false "maybe uninitialized" inside PCL's own line model (impl/sac_model_line.hpp, compiled in here:
# Eigen's 3x3 covariance is filled by computeMeanAndCovarianceMatrix before it is read).
set_source_files_properties(contour_fit_lines.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
