# Spatial algebra, model, kinematics, dynamics (RNEA, CRBA, all terms), axis-typed joints, no heap:
# one unity-built binary (spwbc_tests_dynamics), a CTest per file.
spwbc_add_gtest(test_spatial SOURCES test_spatial.cpp LABELS unit BINARY spwbc_tests_dynamics)
spwbc_add_gtest(test_model SOURCES test_model.cpp LABELS unit BINARY spwbc_tests_dynamics)
spwbc_add_gtest(test_kinematics SOURCES test_kinematics.cpp LABELS unit BINARY spwbc_tests_dynamics)
spwbc_add_gtest(test_dynamics SOURCES test_dynamics.cpp LABELS unit BINARY spwbc_tests_dynamics)
spwbc_add_gtest(test_nomalloc_dynamics SOURCES test_nomalloc_dynamics.cpp LABELS nomalloc BINARY spwbc_tests_dynamics)
spwbc_add_gtest(test_all_terms SOURCES test_all_terms.cpp LABELS unit BINARY spwbc_tests_dynamics)
spwbc_add_gtest(test_joint_axis SOURCES test_joint_axis.cpp LABELS unit BINARY spwbc_tests_dynamics)
