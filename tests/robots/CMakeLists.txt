# Reference robots other than the biped (the biped's tests live with the layers they exercise).
spwbc_add_gtest(test_humanoid SOURCES test_humanoid.cpp LABELS unit BINARY spwbc_tests_dynamics)
