# Compiles SOURCE with CXX (syntax only) and passes if the compilation fails with the sentence given
# on the source's first line ("// expect: <sentence>"): user-facing mistakes must be a static_assert
# with a sentence, not a page of template errors. -Wfatal-errors: the sentence must be the first
# error, and the compiler stops there instead of instantiating the rest of the controller.
file(STRINGS ${SOURCE} _first LIMIT_COUNT 1)
string(REGEX REPLACE "^// expect: " "" _expect "${_first}")
execute_process(COMMAND ${CXX} -std=c++20 -fsyntax-only -Wfatal-errors -I${INCLUDE} -I${EIGEN} ${SOURCE}
                RESULT_VARIABLE _rc ERROR_VARIABLE _err OUTPUT_VARIABLE _out)
if(_rc EQUAL 0)
  message(FATAL_ERROR "${SOURCE} compiled, but it should fail with: ${_expect}")
endif()
string(FIND "${_err}" "${_expect}" _pos)
if(_pos EQUAL -1)
  message(FATAL_ERROR "${SOURCE} failed without the expected sentence '${_expect}':\n${_err}")
endif()
string(REGEX MATCHALL "error:" _errors "${_err}")
list(LENGTH _errors _n)
message(STATUS "${SOURCE}: failed as expected ('${_expect}'), ${_n} error line(s)")
