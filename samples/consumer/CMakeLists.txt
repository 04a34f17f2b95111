# An application built against the *installed* pcl_haptic package, as a PCL user would:
#   cmake -S samples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/where/pcl_haptic/is/installed
cmake_minimum_required(VERSION 3.16)
# C as well as C++: PCL's VTK config, pulled in through pcl_haptic's dependencies, needs MPI::MPI_C.
project(consumer C CXX)

find_package(pcl_haptic 0.1 REQUIRED)

add_executable(consumer main.cpp)
# One target brings everything: headers, PCL, Eigen and nlohmann_json usage requirements, C++17.
target_link_libraries(consumer PRIVATE pcl_haptic::pcl_haptic)
