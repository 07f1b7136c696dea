# The hardware-interface layer (include/spwbc/hardware/) and the MuJoCo backend (examples/sim/).
spwbc_add_gtest(test_hardware SOURCES test_hardware.cpp LABELS unit)

spwbc_add_gtest(test_hardware_nomalloc SOURCES test_hardware_nomalloc.cpp LABELS nomalloc)
# Eigen's EIGEN_RUNTIME_NO_MALLOC check is an eigen_assert (compiled out by NDEBUG in Release).
target_compile_options(test_hardware_nomalloc PRIVATE -UNDEBUG)

# The templates of the hardware headers instantiated under the strict flags, both compilers (the
# all-headers check of tests/headers only sees their declarations).
set(_hw_strict_flags -std=c++20 -fno-exceptions -fno-rtti -Wall -Wextra -Werror -Wpedantic -Wshadow)
foreach(cxx g++-12 clang++-14)
  find_program(SPWBC_HW_${cxx}_EXE NAMES ${cxx})
  if(SPWBC_HW_${cxx}_EXE)
    add_test(NAME hardware_strict_${cxx}
      COMMAND ${CMAKE_COMMAND} -DCXX=${SPWBC_HW_${cxx}_EXE} "-DFLAGS=${_hw_strict_flags}"
              -DINCLUDES=${PROJECT_SOURCE_DIR}/include\;/usr/include/eigen3
              -DSOURCES=${CMAKE_CURRENT_SOURCE_DIR}/hardware_strict_instantiations.cpp
              -P ${PROJECT_SOURCE_DIR}/tests/headers/compile_strict.cmake)
    set_tests_properties(hardware_strict_${cxx} PROPERTIES LABELS "headers;unit" TIMEOUT 600)
  endif()
endforeach()

# The MuJoCo backend (label `mujoco`), only where MuJoCo is installed.
if(NOT TARGET mujoco::mujoco)
  message(STATUS "MuJoCo not found: test_mujoco_backend is not built")
  return()
endif()
# spwbc_mujoco_testing (tests/mujoco): examples/sim on the include path, the MJCF paths.
spwbc_add_gtest(test_mujoco_backend SOURCES test_mujoco_backend.cpp LABELS mujoco LIBS spwbc_mujoco_testing)
