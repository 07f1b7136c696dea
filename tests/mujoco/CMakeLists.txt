# Cross-checks against MuJoCo 2.2.2 (label `mujoco`) on models/biped.xml.
if(NOT TARGET mujoco::mujoco)
  message(FATAL_ERROR "MuJoCo (libmujoco-dev) is required for the tests: bash scripts/deps.sh installs it")
endif()


spwbc_add_gtest(test_mujoco_dynamics
  SOURCES test_mujoco_dynamics.cpp
  LABELS mujoco
  LIBS mujoco::mujoco)
