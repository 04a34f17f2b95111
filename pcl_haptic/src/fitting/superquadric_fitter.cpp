#include "pcl_haptic/fitting/superquadric_fitter.h"
#include "pcl_haptic/fitting/impl/superquadric_fitter.hpp"

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

PCL_INSTANTIATE(SuperquadricFitter, (pcl::PointXYZ)(pcl::PointXYZI)(pcl::PointXYZRGB)(pcl::PointXYZRGBA)
                                        (pcl::PointNormal)(pcl::PointXYZINormal))
