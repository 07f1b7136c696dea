# Offline tools: the MJCF generators of the reference robots and the checks that the committed
# models/<robot>.xml are up to date with them.
#
# spwbc_add_mjcf_generator(<robot>): executable spwbc_<robot>_mjcf from <robot>_mjcf.cpp, target
# regenerate_<robot>_mjcf (rewrites models/<robot>.xml) and the CTest <robot>_mjcf_up_to_date.
function(spwbc_add_mjcf_generator robot)
  set(exe spwbc_${robot}_mjcf)
  add_executable(${exe} ${robot}_mjcf.cpp)
  target_link_libraries(${exe} PRIVATE spwbc::spwbc)
  # -O1: run once per regeneration, so compile time is what counts (and the output is the same at
  # any -O: IEEE double arithmetic without contraction or vectorisation, below)
  target_compile_options(${exe} PRIVATE ${SPWBC_WARNINGS} -O1)
  # The committed file must not depend on the build machine: no FMA contraction, no SIMD-width
  # dependent summation order in Eigen (the inertias about the CoM are computed, not copied).
  target_compile_definitions(${exe} PRIVATE EIGEN_DONT_VECTORIZE)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${exe} PRIVATE -ffp-contract=off)
  endif()
  add_custom_target(regenerate_${robot}_mjcf
    COMMAND ${exe} ${PROJECT_SOURCE_DIR}/models/${robot}.xml
    DEPENDS ${exe}
    COMMENT "Regenerating models/${robot}.xml")
  if(SPWBC_BUILD_TESTS)
    add_test(NAME ${robot}_mjcf_up_to_date
      COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:${exe}>
              -DREFERENCE=${PROJECT_SOURCE_DIR}/models/${robot}.xml
              -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/${robot}.xml
              -DTARGET=regenerate_${robot}_mjcf
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.cmake)
    set_tests_properties(${robot}_mjcf_up_to_date PROPERTIES LABELS "unit")
  endif()
endfunction()
spwbc_add_mjcf_generator(biped)
spwbc_add_mjcf_generator(humanoid)

# Offline re-solve of a recorded HQP tick (tools/hqp_replay.hpp) with the reference eq. 11 solver.
add_executable(spwbc_hqp_replay hqp_replay.cpp)
target_include_directories(spwbc_hqp_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spwbc_hqp_replay PRIVATE spwbc::spwbc)
target_compile_options(spwbc_hqp_replay PRIVATE ${SPWBC_WARNINGS} -O1)  # a diagnostic tool: compile time counts

# The model generator (MJCF/URDF -> header) and its CMake function spwbc_generate_model().
add_subdirectory(codegen)
