# Tool support shared by the commands: CLI11 parsing, exit codes, logging. Not installed, not an algorithm.
add_library(pcl_haptic_tool_support STATIC common/tool.cpp common/options.cpp)
target_include_directories(pcl_haptic_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(pcl_haptic_tool_support PUBLIC pcl_haptic CLI11::CLI11)
target_compile_options(pcl_haptic_tool_support PRIVATE ${PCL_HAPTIC_WARNINGS})

# One .cpp per command.
function(pcl_haptic_add_tool name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pcl_haptic_tool_support)
  target_compile_options(${name} PRIVATE ${PCL_HAPTIC_WARNINGS})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

pcl_haptic_add_tool(pcd_remove_outliers)
pcl_haptic_add_tool(pcd_sample_superquadric)
pcl_haptic_add_tool(pcd_sample_contour)
pcl_haptic_add_tool(pcd_fit_plane)
pcl_haptic_add_tool(pcd_fit_superquadric)
