// Every templated class, instantiated in the library for PCL_XYZ_POINT_TYPES, links and runs with PointXYZL and
// PointNormal (see point_types_test_body.h).
#define POINT_TYPES_SUITE PrecompiledPointTypes
#include "point_types_test_body.h"
