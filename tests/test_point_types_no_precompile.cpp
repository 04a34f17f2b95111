// The same tests as test_point_types, compiled with PCL_NO_PRECOMPILE: the headers include their impl/*.hpp and the
// test instantiates every template itself, as PCL's own headers do under that macro.
#define PCL_NO_PRECOMPILE
#define POINT_TYPES_SUITE NoPrecompilePointTypes
#include "point_types_test_body.h"
