# Every public header must compile with -fno-exceptions -fno-rtti -Wall -Wextra -Werror -Wpedantic
# -Wshadow, under GCC 12 and Clang 14 (CTests headers_strict_<compiler>, label `headers`). One
# translation unit, compiled syntax-only: every public header, then the instantiations of every
# layer's templates on the reference robots (tests/*/strict_*.cpp), which share their robot
# instantiations here instead of paying for them once per file.
file(GLOB_RECURSE SPWBC_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/spwbc/*.hpp)
set(SPWBC_STRICT_INSTANTIATIONS ${CMAKE_CURRENT_SOURCE_DIR}/strict_instantiations.cpp
    ${PROJECT_SOURCE_DIR}/tests/locomotion/strict_locomotion.cpp
    ${PROJECT_SOURCE_DIR}/tests/hardware/strict_hardware.cpp)
set(_tu "// Generated: every public header of spwbc, then the strict instantiations.\n")
foreach(h ${SPWBC_PUBLIC_HEADERS})
  string(APPEND _tu "#include <${h}>\n")
endforeach()
foreach(src ${SPWBC_STRICT_INSTANTIATIONS})
  string(APPEND _tu "#include \"${src}\"\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp.tmp "${_tu}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp.tmp ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp COPYONLY)

set(SPWBC_STRICT_FLAGS -std=c++20 -fno-exceptions -fno-rtti -Wall -Wextra -Werror -Wpedantic -Wshadow)
foreach(cxx g++-12 clang++-14)
  find_program(SPWBC_${cxx}_EXE NAMES ${cxx})
  if(SPWBC_${cxx}_EXE)
    add_test(NAME headers_strict_${cxx}
      COMMAND ${CMAKE_COMMAND} -DCXX=${SPWBC_${cxx}_EXE} "-DFLAGS=${SPWBC_STRICT_FLAGS}"
              -DINCLUDES=${PROJECT_SOURCE_DIR}/include\;/usr/include/eigen3
              -DSOURCES=${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp
              -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_strict.cmake)
    # the longest CTests (GCC: ~2 min): COST makes a fresh `ctest -j` start them first, beside the rest
    set_tests_properties(headers_strict_${cxx} PROPERTIES LABELS "headers;unit" TIMEOUT 600 COST 1000)
  else()
    message(WARNING "${cxx} not found: the strict header test for it is not registered")
  endif()
endforeach()
