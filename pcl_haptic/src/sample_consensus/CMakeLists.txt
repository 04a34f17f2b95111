# The superquadric model for PCL's sample-consensus estimators.
pcl_haptic_add_module(sample_consensus
  SOURCES
    sac_model_superquadric.cpp
  # impl/sac_model_superquadric.hpp (installed: users instantiate it) fits and refines through fitting.
  PUBLIC pcl_haptic::fitting pcl_haptic::geometry pcl_sample_consensus)
