# The state-estimation layer (include/spwbc/estimation/): Jacobians vs finite differences,
# synthetic runs (convergence, slip, dropouts, divergence), no heap, and a recorded MuJoCo run.
# The filter itself (BloeschEkf<2>) is compiled once in spwbc_reference_controllers (reference_estimator.hpp).
spwbc_add_gtest(test_estimation SOURCES test_estimation.cpp LABELS unit LIBS spwbc_reference_controllers
                BINARY spwbc_tests_estimation)
spwbc_add_gtest(test_estimation_nomalloc SOURCES test_estimation_nomalloc.cpp LABELS nomalloc BINARY spwbc_tests_estimation)
if(TARGET spwbc_tests_estimation)
  target_include_directories(spwbc_tests_estimation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# The estimator on simulated sensors beside the RD-WBC controller in MuJoCo (label `mujoco`):
# needs MuJoCo and the examples' controller library (examples/sim: spwbc_sim, with the controllers of spwbc_reference_controllers).
if(TARGET mujoco::mujoco AND SPWBC_BUILD_EXAMPLES)
  spwbc_add_gtest(test_estimation_mujoco SOURCES test_estimation_mujoco.cpp LABELS mujoco
                  LIBS spwbc_sim BINARY spwbc_tests_mujoco)
  target_include_directories(spwbc_tests_mujoco PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
