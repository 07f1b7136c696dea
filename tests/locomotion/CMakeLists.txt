# Locomotion layer: gait schedule, swing trajectories, footholds, SRB model, centroidal MPC,
# planner, the planner <-> WBC interface. One binary, registered per label (unit, nomalloc).
if(SPWBC_BUILD_UNIT_TESTS)  # built under ASan + UBSan by scripts/test.sh (tests/CMakeLists.txt)
  add_executable(test_locomotion test_gait_swing_footstep.cpp test_mpc.cpp test_srb_full_model.cpp test_planner.cpp
                 test_wbc_interface.cpp test_swing_spik.cpp)
  target_link_libraries(test_locomotion PRIVATE spwbc_test_common)
  set_target_properties(test_locomotion PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)  # one translation unit
  add_test(NAME test_locomotion COMMAND test_locomotion --gtest_filter=-NoMalloc.*)
  set_tests_properties(test_locomotion PROPERTIES LABELS "unit;sanitizers" TIMEOUT 600)
  add_test(NAME test_locomotion_nomalloc COMMAND test_locomotion --gtest_filter=NoMalloc.*)
  set_tests_properties(test_locomotion_nomalloc PROPERTIES LABELS "nomalloc;sanitizers" TIMEOUT 600)
endif()
# The templates under the strict flags: strict_locomotion.cpp, compiled in the one strict
# translation unit of tests/headers.
