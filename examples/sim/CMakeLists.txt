# examples/sim: the MuJoCo backend (header-only, mujoco_backend.hpp) of the hardware interface,
# as the INTERFACE target spwbc_sim (spwbc + mujoco::mujoco + this directory on the include path).
# Only when MuJoCo is installed (Debian: libmujoco-dev 2.2.2).
if(NOT TARGET mujoco::mujoco)
  message(STATUS "MuJoCo not found: examples/sim (spwbc_sim) is not built")
  return()
endif()


add_library(spwbc_sim INTERFACE)
target_include_directories(spwbc_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spwbc_sim INTERFACE spwbc::spwbc mujoco::mujoco)
target_compile_definitions(spwbc_sim INTERFACE SPWBC_BIPED_MJCF="${PROJECT_SOURCE_DIR}/models/biped.xml"
  SPWBC_HUMANOID_MJCF="${PROJECT_SOURCE_DIR}/models/humanoid.xml")

# The example biped_sim (issue 6): standing, sway / squat tracking and the paper's ball
# disturbances under RD-WBC, FD-WBC or DMC. Each controller type is compiled in its own
# translation unit (a few minutes of compiler time each): they build in parallel, and an edit of
# biped_sim.cpp does not recompile them.
add_library(biped_sim_controllers STATIC controller_rd.cpp controller_fd.cpp controller_dmc.cpp)
target_link_libraries(biped_sim_controllers PUBLIC spwbc::spwbc)
target_compile_options(biped_sim_controllers PRIVATE ${SPWBC_WARNINGS})
add_executable(biped_sim biped_sim.cpp)
target_link_libraries(biped_sim PRIVATE spwbc_sim biped_sim_controllers)
target_compile_options(biped_sim PRIVATE ${SPWBC_WARNINGS})

# A few seconds of simulation (standing, one sway period, one sagittal push): exit code 0 = the
# robot stayed up. Label `mujoco` (needs MuJoCo, like tests/mujoco).
if(SPWBC_BUILD_TESTS)
  foreach(_ctrl rd fd dmc)
    add_test(NAME biped_sim_quick_${_ctrl} COMMAND biped_sim --quick --controller ${_ctrl})
    set_tests_properties(biped_sim_quick_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 300)
  endforeach()
endif()
