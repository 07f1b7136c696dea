# Cross-checks against MuJoCo 2.2.2 (label `mujoco`) on the generated models/biped.xml and
# models/humanoid.xml.
if(NOT TARGET mujoco::mujoco)
  message(FATAL_ERROR "MuJoCo (libmujoco-dev) is required for the tests: bash scripts/deps.sh installs it")
endif()

# What every MuJoCo test uses: the spwbc <-> MuJoCo state map (examples/sim/mujoco_state.hpp), the
# reference robots as test parameters (mujoco_robots.hpp) and the paths of their MJCFs.
add_library(spwbc_mujoco_testing INTERFACE)
target_include_directories(spwbc_mujoco_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples/sim)
target_link_libraries(spwbc_mujoco_testing INTERFACE mujoco::mujoco)
target_compile_definitions(spwbc_mujoco_testing INTERFACE
  SPWBC_BIPED_MJCF="${PROJECT_SOURCE_DIR}/models/biped.xml"
  SPWBC_HUMANOID_MJCF="${PROJECT_SOURCE_DIR}/models/humanoid.xml")

# The MuJoCo cross-checks of every layer share one unity-built binary (spwbc_tests_mujoco).
spwbc_add_gtest(test_mujoco_dynamics SOURCES test_mujoco_dynamics.cpp LABELS mujoco LIBS spwbc_mujoco_testing
                BINARY spwbc_tests_mujoco)
