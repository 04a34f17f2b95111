# One library per folder of the library, PCL's own layout (pcl_common, pcl_filters, ...): a user links the modules
# it uses and gets only their dependencies. A module is declared in the CMakeLists.txt of the folder it builds:
#
#   pcl_haptic_add_module(fitting
#     SOURCES plane_fit.cpp ...                 (listed, never globbed: adding a file is a one-line change)
#     PUBLIC  pcl_haptic::geometry pcl_sample_consensus   (what the module's *headers* include)
#     PRIVATE pcl_search Ceres::ceres)                    (what only its sources include)
#
# gives the target pcl_haptic_<name> (file libpcl_haptic_<name>.{a,so}), its alias pcl_haptic::<name>, and the
# installed component <name> of the package: find_package(pcl_haptic COMPONENTS <name>) imports pcl_haptic::<name>
# and the modules it depends on, and finds only the packages those need. Every module depends on pcl_haptic::common.
# A module may depend only on modules declared before it (the components file lists them in that order).

# Where the package's CMake files go (pcl_hapticConfig.cmake, one <component>Targets.cmake per module).
set(PCL_HAPTIC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_haptic)

# What an installed consumer of <name> must find: the modules it depends on (pcl_haptic::x), the packages behind its
# other dependencies, and the PCL components. A static library hands its PRIVATE dependencies on to the final link
# ($<LINK_ONLY:...> in the export), so they count there; a shared library keeps them to itself.
function(_pcl_haptic_record_component name public private)
  set(seen ${public})
  if(NOT BUILD_SHARED_LIBS)
    list(APPEND seen ${private})
  endif()
  set(modules "")
  if(NOT name STREQUAL "common")
    set(modules common)
  endif()
  set(packages "")
  set(pcl_components "")
  foreach(dep IN LISTS seen)
    if(dep MATCHES "^pcl_haptic::(.+)$")
      list(APPEND modules ${CMAKE_MATCH_1})
    elseif(dep MATCHES "^FLANN::")
      list(APPEND pcl_components kdtree)       # PCL's config defines FLANN::FLANN for its kdtree component
    elseif(dep MATCHES "^pcl_(.+)$")
      list(APPEND pcl_components ${CMAKE_MATCH_1})
    elseif(dep MATCHES "^([A-Za-z0-9_]+)::")
      list(APPEND packages ${CMAKE_MATCH_1})
    else()
      message(FATAL_ERROR "pcl_haptic module ${name}: dependency '${dep}' is neither pcl_haptic::<module>, "
                          "pcl_<PCL component> nor a <Package>::<target>")
    endif()
  endforeach()
  get_property(known GLOBAL PROPERTY PCL_HAPTIC_COMPONENTS)
  foreach(module IN LISTS modules)
    if(NOT module IN_LIST known)
      message(FATAL_ERROR "pcl_haptic module ${name} depends on ${module}, which is not declared before it")
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY PCL_HAPTIC_COMPONENTS ${name})
  string(APPEND entry
    "set(pcl_haptic_${name}_MODULES ${modules})\n"
    "set(pcl_haptic_${name}_PACKAGES ${packages})\n"
    "set(pcl_haptic_${name}_PCL_COMPONENTS ${pcl_components})\n")
  set_property(GLOBAL APPEND_STRING PROPERTY PCL_HAPTIC_COMPONENTS_FILE "${entry}")
endfunction()

# The header-only base every module depends on: include directories, C++17, the generated version.h.
function(pcl_haptic_add_common_module)
  add_library(pcl_haptic_common INTERFACE)
  add_library(pcl_haptic::common ALIAS pcl_haptic_common)
  set_target_properties(pcl_haptic_common PROPERTIES EXPORT_NAME common)
  target_compile_features(pcl_haptic_common INTERFACE cxx_std_17)
  target_include_directories(pcl_haptic_common INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/pcl_haptic/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS pcl_haptic_common EXPORT pcl_haptic_commonTargets)
  install(EXPORT pcl_haptic_commonTargets NAMESPACE pcl_haptic:: DESTINATION ${PCL_HAPTIC_CMAKE_DIR})
  _pcl_haptic_record_component(common "" "")
endfunction()

# pcl_haptic_add_module(<name> [SOURCES <file>...] [INCLUDE_DIR <dir>] [PUBLIC <target>...] [PRIVATE <target>...])
# INCLUDE_DIR: the module's header root in the source tree when it is not pcl_haptic/include (io/include).
# No SOURCES: a header-only module (an INTERFACE library; PRIVATE makes no sense there).
function(pcl_haptic_add_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "INCLUDE_DIR" "SOURCES;PUBLIC;PRIVATE")
  set(target pcl_haptic_${name})
  if(NOT arg_SOURCES)
    if(arg_PRIVATE)
      message(FATAL_ERROR "pcl_haptic_add_module(${name}): a module without SOURCES has no PRIVATE dependencies")
    endif()
    add_library(${target} INTERFACE)
    set(usage INTERFACE)
  else()
    # No STATIC/SHARED here: BUILD_SHARED_LIBS chooses, for every module at once.
    add_library(${target} ${arg_SOURCES})
    set(usage PUBLIC)
    set_target_properties(${target} PROPERTIES
      VERSION ${PROJECT_VERSION}
      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
    target_compile_options(${target} PRIVATE ${PCL_HAPTIC_WARNINGS})
    target_link_libraries(${target} PRIVATE ${arg_PRIVATE})
    if(BUILD_SHARED_LIBS)
      # A static archive linked into this .so (Ceres is one) stays inside it: its symbols are not exported, so a
      # consumer can neither bind to them by accident nor clash with its own copy of that library.
      target_link_options(${target} PRIVATE "LINKER:--exclude-libs,ALL")
    endif()
    set_property(GLOBAL APPEND PROPERTY PCL_HAPTIC_COMPILED_MODULES ${target})
  endif()
  add_library(pcl_haptic::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  if(arg_INCLUDE_DIR)
    target_include_directories(${target} ${usage} $<BUILD_INTERFACE:${arg_INCLUDE_DIR}>)
  endif()
  target_link_libraries(${target} ${usage} pcl_haptic::common ${arg_PUBLIC})
  install(TARGETS ${target} EXPORT pcl_haptic_${name}Targets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT pcl_haptic_${name}Targets NAMESPACE pcl_haptic:: DESTINATION ${PCL_HAPTIC_CMAKE_DIR})
  set_property(GLOBAL APPEND PROPERTY PCL_HAPTIC_MODULES ${target})
  _pcl_haptic_record_component(${name} "${arg_PUBLIC}" "${arg_PRIVATE}")
endfunction()

# After the last module: the umbrella target pcl_haptic (pcl_haptic::pcl_haptic, every module, for code written
# before the split) and the components file the package config reads.
function(pcl_haptic_finish_modules)
  get_property(targets GLOBAL PROPERTY PCL_HAPTIC_MODULES)
  add_library(pcl_haptic INTERFACE)
  add_library(pcl_haptic::pcl_haptic ALIAS pcl_haptic)
  target_link_libraries(pcl_haptic INTERFACE pcl_haptic_common ${targets})
  install(TARGETS pcl_haptic EXPORT pcl_hapticTargets)
  install(EXPORT pcl_hapticTargets NAMESPACE pcl_haptic:: DESTINATION ${PCL_HAPTIC_CMAKE_DIR})

  get_property(components GLOBAL PROPERTY PCL_HAPTIC_COMPONENTS)
  get_property(entries GLOBAL PROPERTY PCL_HAPTIC_COMPONENTS_FILE)
  file(WRITE ${PROJECT_BINARY_DIR}/pcl_hapticComponents.cmake
    "# Generated by CMake (cmake/pcl_hapticModules.cmake): the package's components, each after those it needs.\n"
    "set(pcl_haptic_ALL_COMPONENTS ${components})\n" "${entries}")
  install(FILES ${PROJECT_BINARY_DIR}/pcl_hapticComponents.cmake DESTINATION ${PCL_HAPTIC_CMAKE_DIR})
endfunction()
