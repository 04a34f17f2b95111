find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: one executable per area, discovered into CTest test by test.
function(pcl_haptic_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pcl_haptic GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${PCL_HAPTIC_WARNINGS})
  target_compile_definitions(${name} PRIVATE PCL_HAPTIC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

pcl_haptic_add_test(test_pcd_stream test_pcd_stream.cpp)
pcl_haptic_add_test(test_outlier_removal test_outlier_removal.cpp)
pcl_haptic_add_test(test_superquadric_function test_superquadric_function.cpp)
pcl_haptic_add_test(test_superquadric_sampling test_superquadric_sampling.cpp)
pcl_haptic_add_test(test_synthetic_cloud test_synthetic_cloud.cpp)
pcl_haptic_add_test(test_surface_distance test_surface_distance.cpp)
pcl_haptic_add_test(test_superquadric_mesh test_superquadric_mesh.cpp)
pcl_haptic_add_test(test_fuzz_regressions test_fuzz_regressions.cpp)
pcl_haptic_add_test(test_plane_fit test_plane_fit.cpp)
pcl_haptic_add_test(test_contour_fit test_contour_fit.cpp)
pcl_haptic_add_test(test_contour_sampler test_contour_sampler.cpp)

# End-to-end tests: the real tools on generated data, driven by shell scripts.
function(pcl_haptic_add_e2e name)
  add_test(NAME e2e.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/${name}.sh)
  set_tests_properties(e2e.${name} PROPERTIES ENVIRONMENT "PATH=$<TARGET_FILE_DIR:pcd_remove_outliers>:$ENV{PATH};E2E_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data" TIMEOUT 300)
endfunction()

pcl_haptic_add_e2e(remove_outliers)
pcl_haptic_add_e2e(sample_superquadric)
pcl_haptic_add_e2e(fit_plane)

if(PCL_HAPTIC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(PCL_HAPTIC_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
pcl_haptic_add_test(test_superquadric_refiner test_superquadric_refiner.cpp)
pcl_haptic_add_test(test_superquadric_fit test_superquadric_fit.cpp)
pcl_haptic_add_test(test_superquadric_sac test_superquadric_sac.cpp)
pcl_haptic_add_e2e(fit_superquadric)
# White-box test of the refiner's private cost functions.
pcl_haptic_add_test(test_superquadric_costs test_superquadric_costs.cpp)
target_include_directories(test_superquadric_costs PRIVATE ${PROJECT_SOURCE_DIR}/pcl_haptic/src)
# Every templated class with PointXYZL / PointNormal, from the library's instantiations and with PCL_NO_PRECOMPILE.
pcl_haptic_add_test(test_point_types test_point_types.cpp)
pcl_haptic_add_test(test_point_types_no_precompile test_point_types_no_precompile.cpp)
