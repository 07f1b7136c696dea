# Loop constraints and forward closed-loop kinematics against MuJoCo 2.2.2 (label `mujoco`) on
# models/biped.xml and models/humanoid.xml: efc_J rows of the <connect> equalities, and the
# settled passive joints.
if(NOT TARGET mujoco::mujoco)
  message(FATAL_ERROR "MuJoCo (libmujoco-dev) is required for the tests: bash scripts/deps.sh installs it")
endif()
spwbc_add_gtest(test_loops_mujoco SOURCES test_loops_mujoco.cpp LABELS mujoco LIBS spwbc_mujoco_testing
                BINARY spwbc_tests_mujoco)
