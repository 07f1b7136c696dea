# cmake -DCXX=... -DFLAGS=... -DINCLUDES=... -DSOURCES=... -P compile_strict.cmake
set(inc_flags)
foreach(i ${INCLUDES})
  list(APPEND inc_flags -I${i})
endforeach()
foreach(src ${SOURCES})
  message(STATUS "${CXX} ${FLAGS} -fsyntax-only ${src}")
  execute_process(COMMAND ${CXX} ${FLAGS} ${inc_flags} -fsyntax-only ${src}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "strict compile of ${src} with ${CXX} failed:\n${out}${err}")
  endif()
endforeach()
message(STATUS "all sources compiled cleanly with ${CXX}")
