# examples/sim: the MuJoCo backend (header-only, mujoco_backend.hpp) of the hardware interface,
# as the INTERFACE target spwbc_sim (spwbc + mujoco::mujoco + the controllers + this directory on
# the include path). Only when MuJoCo is installed (Debian: libmujoco-dev 2.2.2).
# spwbc_sim_controllers: the reference robots' controllers behind the example's SimController
# interface (sim_controllers.cpp; the controllers themselves from spwbc_reference_controllers).
add_library(spwbc_sim_controllers STATIC sim_controllers.cpp)
target_include_directories(spwbc_sim_controllers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spwbc_sim_controllers PUBLIC spwbc_reference_controllers)
target_compile_definitions(spwbc_sim_controllers PUBLIC SPWBC_BIPED_MJCF="${PROJECT_SOURCE_DIR}/models/biped.xml"
  SPWBC_HUMANOID_MJCF="${PROJECT_SOURCE_DIR}/models/humanoid.xml")
target_compile_options(spwbc_sim_controllers PRIVATE ${SPWBC_WARNINGS})

if(NOT TARGET mujoco::mujoco)
  message(STATUS "MuJoCo not found: examples/sim (spwbc_sim) is not built")
  return()
endif()

add_library(spwbc_sim INTERFACE)
target_link_libraries(spwbc_sim INTERFACE spwbc::spwbc mujoco::mujoco spwbc_sim_controllers)

# The example biped_sim: standing, sway / squat tracking and the paper's ball disturbances under
# RD-WBC, FD-WBC or DMC, for each reference robot. The controllers come compiled from
# spwbc_reference_controllers (examples/reference_controllers), so an edit of the example does not
# recompile them.
add_executable(biped_sim biped_sim.cpp)
target_link_libraries(biped_sim PRIVATE spwbc_sim)
target_compile_options(biped_sim PRIVATE ${SPWBC_WARNINGS})

# A few seconds of simulation (standing, one sway period, one sagittal push): exit code 0 = the
# robot stayed up. Label `mujoco` (needs MuJoCo, like tests/mujoco).
if(SPWBC_BUILD_TESTS)
  foreach(_ctrl rd fd dmc)
    add_test(NAME biped_sim_quick_${_ctrl} COMMAND biped_sim --quick --controller ${_ctrl})
    set_tests_properties(biped_sim_quick_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 300)
    add_test(NAME humanoid_sim_quick_${_ctrl} COMMAND biped_sim --robot humanoid --quick --controller ${_ctrl})
    set_tests_properties(humanoid_sim_quick_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 300)
  endforeach()
endif()
