# Locomotion layer: gait schedule, swing trajectories, footholds, centroidal MPC, planner.
# One binary (the MPC and the biped model are the expensive instantiations), registered per label.
add_executable(test_locomotion test_mpc.cpp)
target_link_libraries(test_locomotion PRIVATE spwbc_test_common)
add_test(NAME test_locomotion COMMAND test_locomotion --gtest_filter=-NoMalloc.*)
set_tests_properties(test_locomotion PROPERTIES LABELS unit TIMEOUT 600)
add_test(NAME test_locomotion_nomalloc COMMAND test_locomotion --gtest_filter=NoMalloc.*)
set_tests_properties(test_locomotion_nomalloc PROPERTIES LABELS nomalloc TIMEOUT 600)
