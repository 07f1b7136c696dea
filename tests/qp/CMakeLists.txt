spwbc_add_gtest(test_dense_qp SOURCES test_dense_qp.cpp LABELS unit)
spwbc_add_gtest(test_hqp SOURCES test_hqp.cpp LABELS unit)
# the reference eq. 11 solver lives in tools/ (shared with spwbc_hqp_replay)
target_include_directories(test_hqp PRIVATE ${PROJECT_SOURCE_DIR}/tools)
spwbc_add_gtest(test_qp_nomalloc SOURCES test_qp_nomalloc.cpp LABELS nomalloc)
# Status fuzz (a few seconds; SPWBC_QP_FUZZ_PROBLEMS=1000000 for the long local run).
spwbc_add_gtest(test_qp_fuzz SOURCES test_qp_fuzz.cpp LABELS "fuzz;unit")
