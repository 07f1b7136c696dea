include(GoogleTest)
find_package(GTest REQUIRED CONFIG)

# Shared test helpers: counting global operator new, worst-error reporting, random states.
add_library(spwbc_test_common STATIC common/alloc_counter.cpp)
target_include_directories(spwbc_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(spwbc_test_common PUBLIC spwbc::spwbc GTest::gtest GTest::gtest_main)
target_compile_definitions(spwbc_test_common PUBLIC EIGEN_RUNTIME_NO_MALLOC
  SPWBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPWBC_BINARY_DIR="${PROJECT_BINARY_DIR}")
# Tests keep Eigen's assertions (bounds checks and the EIGEN_RUNTIME_NO_MALLOC check, which is an
# eigen_assert) even in Release builds: without -UNDEBUG the no-heap tests could not fail on an
# Eigen allocation.
target_compile_options(spwbc_test_common PUBLIC ${SPWBC_WARNINGS} -UNDEBUG)
# Test code is compiled at -O1 whatever the build type (it checks results, never speed; the
# controllers the tests link come from spwbc_reference_controllers at the build's -O3): 38 % less
# compile time than -O3 on the largest test binary (docs/benchmarks.md, compile cost).
target_compile_options(spwbc_test_common PUBLIC -O1)
# The tests are unity builds (below): a test file's anonymous-namespace fixture is then "from an
# included file" for GCC's -Wsubobject-linkage, a false alarm inside one translation unit.
target_compile_options(spwbc_test_common PUBLIC $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)

# The unit-test binaries: their CTests (and those of test_wbc and test_locomotion) carry the label
# `sanitizers`; scripts/test_sanitizers.sh builds exactly these targets under ASan + UBSan
# (build-asan/) and runs `ctest -L sanitizers` there (keep its target list in step with this one).
# With SPWBC_BUILD_UNIT_TESTS=OFF (scripts/test.sh's Release tree) none of them is built.
set(SPWBC_SANITIZED_BINARIES spwbc_tests_dynamics spwbc_tests_loops spwbc_tests_qp spwbc_tests_hardware
    spwbc_tests_estimation)

# The tests of one layer share one executable built as a unity build: all its sources in one
# translation unit, so that the robot models, algorithms and solvers they all instantiate compile
# once per layer instead of once per file (compile cost: docs/benchmarks.md). Each source is still
# its own CTest (a --gtest_filter over the suites the file defines).
#
# spwbc_test_binary(<binary>): the libraries its tests need come with spwbc_add_gtest(... LIBS).
function(spwbc_test_binary binary)
  if(binary IN_LIST SPWBC_SANITIZED_BINARIES AND NOT SPWBC_BUILD_UNIT_TESTS)
    return()
  endif()
  add_executable(${binary})
  target_link_libraries(${binary} PRIVATE spwbc_test_common)
  set_target_properties(${binary} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endfunction()

# spwbc_add_gtest(<name> SOURCES <files...> LABELS <labels...> [LIBS <libs...>] [BINARY <binary>])
# Without BINARY: its own executable <name>. With BINARY: the sources join that layer binary and
# the CTest <name> runs the GoogleTest suites they define.
function(spwbc_add_gtest name)
  cmake_parse_arguments(ARG "" "BINARY" "SOURCES;LABELS;LIBS" ${ARGN})
  if(ARG_BINARY IN_LIST SPWBC_SANITIZED_BINARIES AND NOT SPWBC_BUILD_UNIT_TESTS)
    return()
  endif()
  if(NOT ARG_BINARY)
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE spwbc_test_common ${ARG_LIBS})
    add_test(NAME ${name} COMMAND ${name} --gtest_brief=0)
  else()
    target_sources(${ARG_BINARY} PRIVATE ${ARG_SOURCES})
    if(ARG_LIBS)
      target_link_libraries(${ARG_BINARY} PRIVATE ${ARG_LIBS})
    endif()
    set(_filter)
    foreach(src ${ARG_SOURCES})
      file(STRINGS ${src} _lines REGEX "^(TEST|TEST_F|TEST_P|TYPED_TEST)\\([A-Za-z0-9_]+,")
      foreach(_line ${_lines})
        string(REGEX MATCH "^([A-Z_]+)\\(([A-Za-z0-9_]+)," _m "${_line}")
        if(CMAKE_MATCH_1 STREQUAL "TYPED_TEST")
          list(APPEND _filter "${CMAKE_MATCH_2}/*")
        elseif(CMAKE_MATCH_1 STREQUAL "TEST_P")
          list(APPEND _filter "*/${CMAKE_MATCH_2}.*")
        else()
          list(APPEND _filter "${CMAKE_MATCH_2}.*")
        endif()
      endforeach()
    endforeach()
    list(REMOVE_DUPLICATES _filter)
    if(NOT _filter)
      message(FATAL_ERROR "spwbc_add_gtest(${name}): no TEST(...) found in ${ARG_SOURCES}")
    endif()
    string(REPLACE ";" ":" _filter "${_filter}")
    add_test(NAME ${name} COMMAND ${ARG_BINARY} --gtest_brief=0 --gtest_filter=${_filter})
  endif()
  set(_labels ${ARG_LABELS})
  if(ARG_BINARY IN_LIST SPWBC_SANITIZED_BINARIES)
    list(APPEND _labels sanitizers)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${_labels}" TIMEOUT 600)
endfunction()

# The layer binaries (created here: a layer's MuJoCo tests live in several directories).
spwbc_test_binary(spwbc_tests_dynamics)
spwbc_test_binary(spwbc_tests_loops)
spwbc_test_binary(spwbc_tests_qp)
spwbc_test_binary(spwbc_tests_hardware)
spwbc_test_binary(spwbc_tests_estimation)
if(TARGET mujoco::mujoco)
  spwbc_test_binary(spwbc_tests_mujoco)
endif()

file(GLOB SPWBC_TEST_SUBDIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${SPWBC_TEST_SUBDIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

