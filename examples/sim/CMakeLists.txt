# examples/sim: the MuJoCo backend (header-only, mujoco_backend.hpp) of the hardware interface,
# as the INTERFACE target spwbc_sim (spwbc + mujoco::mujoco + this directory on the include path).
# Only when MuJoCo is installed (Debian: libmujoco-dev 2.2.2).
# The example biped_sim: standing, sway / squat tracking and the paper's ball disturbances under
# RD-WBC, FD-WBC or DMC, for each reference robot. Each (robot, formulation) controller is compiled
# in its own translation unit from controller.cpp (one wbc::Wbc type instantiates one HQP per
# contact mode): they build in parallel, and an edit of biped_sim.cpp does not recompile them.
set(SPWBC_SIM_PAIRS biped:RD:rd biped:FD:fd biped:DMC:dmc humanoid:RD:rd humanoid:FD:fd humanoid:DMC:dmc)
set(_objs)
foreach(_pair ${SPWBC_SIM_PAIRS})
  string(REPLACE ":" ";" _p ${_pair})
  list(GET _p 0 _robot)
  list(GET _p 1 _form)
  list(GET _p 2 _name)
  add_library(sim_controller_${_robot}_${_name} OBJECT controller.cpp)
  target_link_libraries(sim_controller_${_robot}_${_name} PRIVATE spwbc::spwbc)
  target_include_directories(sim_controller_${_robot}_${_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(sim_controller_${_robot}_${_name} PRIVATE SPWBC_SIM_ROBOT=${_robot}
    SPWBC_SIM_FORMULATION=${_form} SPWBC_SIM_NAME="${_name}" SPWBC_BIPED_MJCF="${PROJECT_SOURCE_DIR}/models/biped.xml"
    SPWBC_HUMANOID_MJCF="${PROJECT_SOURCE_DIR}/models/humanoid.xml")
  target_compile_options(sim_controller_${_robot}_${_name} PRIVATE ${SPWBC_WARNINGS})
  list(APPEND _objs $<TARGET_OBJECTS:sim_controller_${_robot}_${_name}>)
endforeach()
add_library(biped_sim_controllers STATIC ${_objs})
target_link_libraries(biped_sim_controllers PUBLIC spwbc::spwbc)

if(NOT TARGET mujoco::mujoco)
  message(STATUS "MuJoCo not found: examples/sim (spwbc_sim) is not built")
  return()
endif()


add_library(spwbc_sim INTERFACE)
target_include_directories(spwbc_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spwbc_sim INTERFACE spwbc::spwbc mujoco::mujoco)
target_compile_definitions(spwbc_sim INTERFACE SPWBC_BIPED_MJCF="${PROJECT_SOURCE_DIR}/models/biped.xml"
  SPWBC_HUMANOID_MJCF="${PROJECT_SOURCE_DIR}/models/humanoid.xml")

add_executable(biped_sim biped_sim.cpp)
target_link_libraries(biped_sim PRIVATE spwbc_sim biped_sim_controllers)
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
