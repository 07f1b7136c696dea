# The hardware-interface layer (include/spwbc/hardware/) and the MuJoCo backend (examples/sim/).
# test_hardware and test_hardware_nomalloc: one unity-built binary (spwbc_tests_hardware).
spwbc_add_gtest(test_hardware SOURCES test_hardware.cpp LABELS unit BINARY spwbc_tests_hardware)

spwbc_add_gtest(test_hardware_nomalloc SOURCES test_hardware_nomalloc.cpp LABELS nomalloc BINARY spwbc_tests_hardware)

# The templates of the hardware headers under the strict flags: strict_hardware.cpp, compiled in
# the one strict translation unit of tests/headers.

# The MuJoCo backend (label `mujoco`), only where MuJoCo is installed.
if(NOT TARGET mujoco::mujoco)
  message(STATUS "MuJoCo not found: test_mujoco_backend is not built")
  return()
endif()
# spwbc_mujoco_testing (tests/mujoco): examples/sim on the include path, the MJCF paths.
spwbc_add_gtest(test_mujoco_backend SOURCES test_mujoco_backend.cpp LABELS mujoco LIBS spwbc_mujoco_testing
                BINARY spwbc_tests_mujoco)
