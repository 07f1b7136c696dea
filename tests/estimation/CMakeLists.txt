# The state-estimation layer (include/spwbc/estimation/): Jacobians vs finite differences,
# synthetic runs (convergence, slip, dropouts, divergence), no heap, and a recorded MuJoCo run.
spwbc_add_gtest(test_estimation SOURCES test_estimation.cpp LABELS unit)
spwbc_add_gtest(test_estimation_nomalloc SOURCES test_estimation_nomalloc.cpp LABELS nomalloc)

# The estimator on simulated sensors beside the RD-WBC controller in MuJoCo (label `mujoco`):
# needs MuJoCo and the examples' controller library (examples/sim, biped_sim_controllers).
if(TARGET mujoco::mujoco AND SPWBC_BUILD_EXAMPLES)
  spwbc_add_gtest(test_estimation_mujoco SOURCES test_estimation_mujoco.cpp LABELS mujoco
                  LIBS spwbc_sim biped_sim_controllers)
endif()
