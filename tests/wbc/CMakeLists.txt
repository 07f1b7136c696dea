# One binary, one translation unit (unity build), registered per label. The controllers are linked
# from spwbc_reference_controllers (compiled once per build, Release flags: Eigen's assertions are
# off inside them, and their no-heap proof is the counting malloc of tests/common).
if(SPWBC_BUILD_UNIT_TESTS)  # built under ASan + UBSan by scripts/test.sh (tests/CMakeLists.txt)
  add_executable(test_wbc test_wbc.cpp test_wbc_nomalloc.cpp test_wbc_replay.cpp test_torque_conversion.cpp test_serial_model.cpp
    test_humanoid_wbc.cpp test_bad_input.cpp test_support_frame.cpp)
  target_link_libraries(test_wbc PRIVATE spwbc_test_common spwbc_reference_controllers)
  set_target_properties(test_wbc PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  target_include_directories(test_wbc PRIVATE ${PROJECT_SOURCE_DIR}/tools ${PROJECT_SOURCE_DIR}/examples)
  add_test(NAME test_wbc COMMAND test_wbc --gtest_filter=-NoMalloc.*:BadInput.*)
  set_tests_properties(test_wbc PROPERTIES LABELS "unit;sanitizers" TIMEOUT 900)
  add_test(NAME test_wbc_nomalloc COMMAND test_wbc --gtest_filter=NoMalloc.*)
  set_tests_properties(test_wbc_nomalloc PROPERTIES LABELS "nomalloc;sanitizers" TIMEOUT 900)
  # The bad-input table (every reference controller; statuses, clamped finite output, no heap).
  add_test(NAME bad_input_table COMMAND test_wbc --gtest_filter=BadInput.*)
  set_tests_properties(bad_input_table PROPERTIES LABELS "unit;nomalloc;sanitizers" TIMEOUT 900)
  add_test(NAME hqp_replay_tool COMMAND spwbc_hqp_replay ${CMAKE_CURRENT_BINARY_DIR}/replay_rd_ds.txt)
  set_tests_properties(hqp_replay_tool PROPERTIES LABELS "unit;sanitizers" DEPENDS test_wbc)
endif()
# User-facing compile errors are static_asserts with a sentence (compile_errors/*.cpp, syntax only).
file(GLOB SPWBC_COMPILE_ERROR_CASES ${CMAKE_CURRENT_SOURCE_DIR}/compile_errors/*.cpp)
foreach(src ${SPWBC_COMPILE_ERROR_CASES})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME wbc_compile_error_${name}
    COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DSOURCE=${src} -DINCLUDE=${PROJECT_SOURCE_DIR}/include
            -DEIGEN=/usr/include/eigen3 -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_errors/check_compile_error.cmake)
  set_tests_properties(wbc_compile_error_${name} PROPERTIES LABELS "unit;headers" TIMEOUT 300)
endforeach()
