# One unity-built binary (spwbc_tests_qp), a CTest per file.
spwbc_add_gtest(test_dense_qp SOURCES test_dense_qp.cpp LABELS unit BINARY spwbc_tests_qp)
spwbc_add_gtest(test_hqp SOURCES test_hqp.cpp LABELS unit BINARY spwbc_tests_qp)
# the reference eq. 11 solver lives in tools/ (shared with spwbc_hqp_replay)
if(TARGET spwbc_tests_qp)
  target_include_directories(spwbc_tests_qp PRIVATE ${PROJECT_SOURCE_DIR}/tools)
endif()
spwbc_add_gtest(test_qp_nomalloc SOURCES test_qp_nomalloc.cpp LABELS nomalloc BINARY spwbc_tests_qp)
# Status fuzz (a few seconds; SPWBC_QP_FUZZ_PROBLEMS=1000000 for the long local run).
spwbc_add_gtest(test_qp_fuzz SOURCES test_qp_fuzz.cpp LABELS "fuzz;unit" BINARY spwbc_tests_qp)
