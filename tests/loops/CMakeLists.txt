# Kinematic loops: constraints (FD), solvers (closed form, four-bar, knee), no-heap.
# One unity-built binary (spwbc_tests_loops), a CTest per file.
spwbc_add_gtest(test_loop_constraints SOURCES test_loop_constraints.cpp LABELS unit BINARY spwbc_tests_loops)
spwbc_add_gtest(test_loop_solvers SOURCES test_loop_solvers.cpp LABELS unit BINARY spwbc_tests_loops)
spwbc_add_gtest(test_loops_nomalloc SOURCES test_loops_nomalloc.cpp LABELS nomalloc BINARY spwbc_tests_loops)
if(TARGET spwbc_tests_loops)
  target_include_directories(spwbc_tests_loops PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
