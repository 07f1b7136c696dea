cmake_minimum_required(VERSION 3.25)
project(spwbc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only, fixed-size rigid-body dynamics and whole-body control for series-parallel legged robots")

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPWBC_BUILD_TESTS "Build the spwbc tests" ${PROJECT_IS_TOP_LEVEL})
option(SPWBC_BUILD_BENCHMARKS "Build the spwbc benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SPWBC_BUILD_EXAMPLES "Build the spwbc examples" ${PROJECT_IS_TOP_LEVEL})
# The unit-test binaries (every CTest labelled `sanitizers`: the layers, test_wbc, test_locomotion).
# scripts/test.sh builds them once, under ASan + UBSan in build-asan/, and turns them off in its
# Release tree build/, which keeps the MuJoCo, simulation, header and install tests.
option(SPWBC_BUILD_UNIT_TESTS "Build the unit-test binaries (with SPWBC_BUILD_TESTS)" ON)

find_package(Eigen3 3.4 REQUIRED CONFIG)
set(CMAKE_CXX_EXTENSIONS OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_library(spwbc INTERFACE)
add_library(spwbc::spwbc ALIAS spwbc)
target_compile_features(spwbc INTERFACE cxx_std_20)
target_include_directories(spwbc INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(spwbc INTERFACE Eigen3::Eigen)

install(TARGETS spwbc EXPORT spwbcTargets)
install(DIRECTORY include/spwbc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT spwbcTargets NAMESPACE spwbc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spwbc)
configure_package_config_file(cmake/spwbcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/spwbcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spwbc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/spwbcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/spwbcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/spwbcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spwbc)
install(FILES cmake/spwbcGenerateModel.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spwbc)
include(cmake/spwbcGenerateModel.cmake)  # spwbc_generate_model(), also for the in-tree tests
install(FILES models/biped.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/spwbc/models OPTIONAL)

# MuJoCo 2.2.2 (Debian's libmujoco-dev): the tests' independent reference and the robot of the
# simulation example. Optional; found once here so every subdirectory sees mujoco::mujoco.
if(SPWBC_BUILD_TESTS OR SPWBC_BUILD_EXAMPLES OR SPWBC_BUILD_BENCHMARKS)
  find_package(mujoco CONFIG QUIET)
  if(mujoco_FOUND)
    # Debian's package lists the non-existent /usr/include/libqhull_r/ in mujoco::mujoco's include
    # directories (it belongs to libqhull-dev, and no header there is needed); CMake refuses
    # imported targets with non-existent include paths, so drop those.
    get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
    if(_mj_inc)
      set(_mj_inc_ok)
      foreach(_dir IN LISTS _mj_inc)
        if(EXISTS "${_dir}")
          list(APPEND _mj_inc_ok "${_dir}")
        endif()
      endforeach()
      set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_inc_ok}")
    endif()
  endif()
endif()

# The deployment configuration of a controller: code generated for this machine's CPU (AVX2, FMA,
# AVX-512 where present) for every target of ours, the reference controllers included. Off by default
# so that binaries and test tolerances stay those of the portable x86-64 baseline (docs/benchmarks.md).
option(SPWBC_NATIVE "Compile every spwbc target with -march=native" OFF)
if(SPWBC_NATIVE)
  add_compile_options(-march=native)
endif()

# Warnings used for every target of ours (not propagated to users).
set(SPWBC_WARNINGS -Wall -Wextra -Werror -Wno-error=deprecated-declarations)

# The reference robots' controllers, compiled once and shared by the tests, benchmarks and examples.
if(SPWBC_BUILD_TESTS OR SPWBC_BUILD_EXAMPLES OR SPWBC_BUILD_BENCHMARKS)
  add_subdirectory(examples/reference_controllers)
endif()
if(SPWBC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPWBC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SPWBC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
# Offline tools (MJCF generator, replay): built with the tests/examples, not installed as headers.
if((SPWBC_BUILD_TESTS OR SPWBC_BUILD_EXAMPLES) AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()
