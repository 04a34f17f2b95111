# Outlier removal on PCLPointCloud2 clouds (every field kept).
pcl_haptic_add_module(filters
  SOURCES
    outlier_removal.cpp
  PUBLIC pcl_common                           # pcl/PCLPointCloud2.h in the header
  PRIVATE pcl_filters)                        # PCL's statistical and radius outlier removal
