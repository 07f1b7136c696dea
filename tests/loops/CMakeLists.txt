# Kinematic loops: constraints (FD), solvers (closed form, four-bar, knee), no-heap.
spwbc_add_gtest(test_loop_constraints SOURCES test_loop_constraints.cpp LABELS unit)
target_include_directories(test_loop_constraints PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_loop_solvers.cpp)
  spwbc_add_gtest(test_loop_solvers SOURCES test_loop_solvers.cpp LABELS unit)
  target_include_directories(test_loop_solvers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_loops_nomalloc.cpp)
  spwbc_add_gtest(test_loops_nomalloc SOURCES test_loops_nomalloc.cpp LABELS nomalloc)
  target_include_directories(test_loops_nomalloc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Eigen's EIGEN_RUNTIME_NO_MALLOC check is an eigen_assert (compiled out by NDEBUG in Release) and
  # Eigen allocates with malloc, not operator new: keep the assertions on in this binary.
  target_compile_options(test_loops_nomalloc PRIVATE -UNDEBUG)
endif()
