# Outlier removal on PCLPointCloud2 clouds (every field kept).
pcl_haptic_add_module(filters
  SOURCES
    outlier_removal.cpp
  PUBLIC pcl_common                           # pcl/PCLPointCloud2.h in the header
  PRIVATE pcl_filters FLANN::FLANN)           # PCL's statistical and radius outlier removal, on a FLANN k-d tree
# PCL's filters, compiled here from PCL's own templates (PCL_NO_PRECOMPILE, PCL's switch for that) instead of
# called in libpcl_filters: that library and the four it needs (sample_consensus, search, kdtree, octree) are bound
# symbol by symbol when a process starts, which made pcd_remove_outliers start 1.6x slower than PCL's own tools;
# compiled in, only FLANN's liblz4 is added to what pcl_io loads anyway (bench_startup). No PCL_INSTANTIATE here:
# the switch also empties that macro.
target_compile_definitions(pcl_haptic_filters PRIVATE PCL_NO_PRECOMPILE)
