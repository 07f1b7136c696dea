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

# spwbc_add_gtest(<name> SOURCES <files...> LABELS <labels...> [LIBS <libs...>])
function(spwbc_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE spwbc_test_common ${ARG_LIBS})
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=0)
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 600)
endfunction()

file(GLOB SPWBC_TEST_SUBDIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${SPWBC_TEST_SUBDIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
