# cmake -DGENERATOR=<exe> -DREFERENCE=<committed file> -DOUTPUT=<scratch file> -P check_generated.cmake
# Regenerates a file and fails unless it is byte-identical to the committed one.
execute_process(COMMAND ${GENERATOR} ${OUTPUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${GENERATOR} failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUTPUT} ${REFERENCE} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "${REFERENCE} is out of date with the spwbc model (regenerated: ${OUTPUT}).\n"
          "Regenerate it with:\n  ${GENERATOR} ${REFERENCE}\n"
          "or: cmake --build <build> --target ${TARGET}")
endif()
message(STATUS "${REFERENCE} is up to date")
