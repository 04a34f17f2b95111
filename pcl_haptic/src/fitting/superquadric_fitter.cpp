#include "pcl_haptic/fitting/superquadric_fitter.h"

#ifndef PCL_NO_PRECOMPILE
#include "pcl_haptic/fitting/impl/superquadric_fitter.hpp"

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

PCL_INSTANTIATE(SuperquadricFitter, PCL_XYZ_POINT_TYPES)
#endif  // PCL_NO_PRECOMPILE
