# Locomotion layer: gait schedule, swing trajectories, footholds, SRB model, centroidal MPC,
# planner. One binary, registered per label (unit, nomalloc).
add_executable(test_locomotion test_gait_swing_footstep.cpp test_mpc.cpp test_srb_full_model.cpp test_planner.cpp)
target_link_libraries(test_locomotion PRIVATE spwbc_test_common)
add_test(NAME test_locomotion COMMAND test_locomotion --gtest_filter=-NoMalloc.*)
set_tests_properties(test_locomotion PROPERTIES LABELS unit TIMEOUT 600)
add_test(NAME test_locomotion_nomalloc COMMAND test_locomotion --gtest_filter=NoMalloc.*)
set_tests_properties(test_locomotion_nomalloc PROPERTIES LABELS nomalloc TIMEOUT 600)
# The templates under the strict flags of tests/headers (compiled as part of the build).
add_library(spwbc_strict_locomotion OBJECT strict_locomotion.cpp)
target_link_libraries(spwbc_strict_locomotion PRIVATE spwbc::spwbc)
target_compile_options(spwbc_strict_locomotion PRIVATE -std=c++20 -fno-exceptions -fno-rtti -Wall -Wextra -Werror
                       -Wpedantic -Wshadow)
