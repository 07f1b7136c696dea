# The model generator: headers generated at build time by spwbc_generate_model() from the MJCF
# files here and from models/biped.xml, all checked in ONE test binary (compile cost); the bad
# models must fail with a message naming the element and its line; the generated headers compile
# under the strict header flags (label `headers`).
if(NOT TARGET mujoco::mujoco)
  message(FATAL_ERROR "MuJoCo (libmujoco-dev) is required for the tests: bash scripts/deps.sh installs it")
endif()
set(SPWBC_CODEGEN_TARGET spwbc_codegen)  # tools/codegen, configured after tests/
spwbc_add_gtest(test_codegen SOURCES test_codegen.cpp test_loop_roles.cpp test_codegen_wbc.cpp test_codegen_fourbar_knee.cpp LABELS "unit;mujoco;nomalloc"
                LIBS mujoco::mujoco spwbc_reference_controllers)
# the one MuJoCo <-> spwbc state map (examples/sim/mujoco_state.hpp), shared with the backend
target_include_directories(test_codegen PRIVATE ${PROJECT_SOURCE_DIR}/examples/sim)
set(SPWBC_CODEGEN_MODELS fourbar fourbar_reversed knee_leg fourbar_knee ankle ankle_tilted ankle_rotated_motors ball_weld)
spwbc_generate_model(TARGET test_codegen MJCF ${PROJECT_SOURCE_DIR}/models/biped.xml HEADER gen_biped.hpp NAMESPACE gen_biped)
foreach(model ${SPWBC_CODEGEN_MODELS})
  spwbc_generate_model(TARGET test_codegen MJCF ${model}.xml)
endforeach()
spwbc_generate_model(TARGET test_codegen URDF fourbar.urdf LOOPS fourbar_urdf_loops.txt HEADER fourbar_urdf.hpp)

# Unsupported constructs: the tool exits non-zero, names file:line and the element, writes nothing.
foreach(bad tendon slide free_not_root two_joints missing_inertia equality_joint)
  add_test(NAME codegen_rejects_${bad}
    COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:${SPWBC_CODEGEN_TARGET}>
            -DMODEL=${CMAKE_CURRENT_SOURCE_DIR}/bad/${bad}.xml -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/bad_${bad}.hpp
            -DEXPECT_FILE=${CMAKE_CURRENT_SOURCE_DIR}/bad/${bad}.expect
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
  set_tests_properties(codegen_rejects_${bad} PROPERTIES LABELS "unit")
endforeach()

# The generated headers under -fno-exceptions -fno-rtti -Wall -Wextra -Werror -Wpedantic -Wshadow.
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/spwbc_generated/test_codegen)
foreach(cxx g++-12 clang++-14)
  find_program(SPWBC_${cxx}_EXE NAMES ${cxx})
  if(SPWBC_${cxx}_EXE)
    add_test(NAME codegen_headers_strict_${cxx}
      COMMAND ${CMAKE_COMMAND} -DCXX=${SPWBC_${cxx}_EXE}
              "-DFLAGS=-std=c++20;-fno-exceptions;-fno-rtti;-Wall;-Wextra;-Werror;-Wpedantic;-Wshadow"
              -DINCLUDES=${PROJECT_SOURCE_DIR}/include\;/usr/include/eigen3\;${_gen_dir}
              -DSOURCES=${CMAKE_CURRENT_SOURCE_DIR}/strict_generated.cpp
              -P ${PROJECT_SOURCE_DIR}/tests/headers/compile_strict.cmake)
    set_tests_properties(codegen_headers_strict_${cxx} PROPERTIES LABELS "headers;unit" TIMEOUT 600)
  endif()
endforeach()
