# Every public header must compile with -fno-exceptions -fno-rtti -Wall -Wextra -Werror, under GCC
# (the build itself) and under Clang (a CTest, label `headers`).
file(GLOB_RECURSE SPWBC_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/spwbc/*.hpp)
set(_tu "// Generated: includes every public header of spwbc.\n")
foreach(h ${SPWBC_PUBLIC_HEADERS})
  string(APPEND _tu "#include <${h}>\n")
endforeach()
string(APPEND _tu "int spwbc_all_headers_marker() { return 0; }\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp.tmp "${_tu}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp.tmp ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp COPYONLY)

set(SPWBC_STRICT_FLAGS -std=c++20 -fno-exceptions -fno-rtti -Wall -Wextra -Werror -Wpedantic -Wshadow)
add_library(spwbc_strict_headers_gcc OBJECT ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp strict_instantiations.cpp)
target_link_libraries(spwbc_strict_headers_gcc PRIVATE spwbc::spwbc)
target_compile_options(spwbc_strict_headers_gcc PRIVATE ${SPWBC_STRICT_FLAGS})

# A test so that `ctest` alone also proves it, for both compilers.
foreach(cxx g++-12 clang++-14)
  find_program(SPWBC_${cxx}_EXE NAMES ${cxx})
  if(SPWBC_${cxx}_EXE)
    add_test(NAME headers_strict_${cxx}
      COMMAND ${CMAKE_COMMAND} -DCXX=${SPWBC_${cxx}_EXE} "-DFLAGS=${SPWBC_STRICT_FLAGS}"
              -DINCLUDES=${PROJECT_SOURCE_DIR}/include\;/usr/include/eigen3
              -DSOURCES=${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp\;${CMAKE_CURRENT_SOURCE_DIR}/strict_instantiations.cpp
              -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_strict.cmake)
    set_tests_properties(headers_strict_${cxx} PROPERTIES LABELS "headers;unit" TIMEOUT 600)
  else()
    message(WARNING "${cxx} not found: the strict header test for it is not registered")
  endif()
endforeach()
