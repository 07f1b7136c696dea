# Offline tools: the MJCF generator of the reference biped and the check that models/biped.xml is
# up to date with it.
add_executable(spwbc_biped_mjcf biped_mjcf.cpp)
target_link_libraries(spwbc_biped_mjcf PRIVATE spwbc::spwbc)
target_compile_options(spwbc_biped_mjcf PRIVATE ${SPWBC_WARNINGS})
# The committed file must not depend on the build machine: no FMA contraction, no SIMD-width
# dependent summation order in Eigen (the inertias about the CoM are computed, not copied).
target_compile_definitions(spwbc_biped_mjcf PRIVATE EIGEN_DONT_VECTORIZE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(spwbc_biped_mjcf PRIVATE -ffp-contract=off)
endif()

# Rewrites the committed models/biped.xml (run after changing robots/biped.hpp or the writer).
add_custom_target(regenerate_biped_mjcf
  COMMAND spwbc_biped_mjcf ${PROJECT_SOURCE_DIR}/models/biped.xml
  DEPENDS spwbc_biped_mjcf
  COMMENT "Regenerating models/biped.xml")

if(SPWBC_BUILD_TESTS)
  add_test(NAME biped_mjcf_up_to_date
    COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:spwbc_biped_mjcf>
            -DREFERENCE=${PROJECT_SOURCE_DIR}/models/biped.xml
            -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/biped.xml
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.cmake)
  set_tests_properties(biped_mjcf_up_to_date PROPERTIES LABELS "unit")
endif()

# Offline re-solve of a recorded HQP tick (tools/hqp_replay.hpp) with the reference eq. 11 solver.
add_executable(spwbc_hqp_replay hqp_replay.cpp)
target_include_directories(spwbc_hqp_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/qp)
target_link_libraries(spwbc_hqp_replay PRIVATE spwbc::spwbc)
target_compile_options(spwbc_hqp_replay PRIVATE ${SPWBC_WARNINGS})

# The model generator (MJCF/URDF -> header) and its CMake function spwbc_generate_model().
add_subdirectory(codegen)
