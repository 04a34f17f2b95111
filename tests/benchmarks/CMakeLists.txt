# Benchmark programs: each prints a table that reproduces the numbers in the README.
add_executable(bench_superquadric_geometry bench_superquadric_geometry.cpp)
target_link_libraries(bench_superquadric_geometry PRIVATE pcl_haptic)
target_compile_options(bench_superquadric_geometry PRIVATE ${PCL_HAPTIC_WARNINGS})
add_executable(bench_superquadric bench_superquadric.cpp)
target_link_libraries(bench_superquadric PRIVATE pcl_haptic)
target_compile_options(bench_superquadric PRIVATE ${PCL_HAPTIC_WARNINGS})
