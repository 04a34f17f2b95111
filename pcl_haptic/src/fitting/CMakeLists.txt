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
  PUBLIC pcl_haptic::geometry pcl_sample_consensus   # superquadric_fit.h; impl/plane_fit.hpp runs PCL's RANSAC
  PRIVATE pcl_search Ceres::ceres)                   # contour_fit_lines.cpp; the refiner and polygon likelihood
