# spwbc_reference_controllers: the six controllers of the reference robots (biped, humanoid × RD,
# FD, DMC) and their two-foot base estimator, compiled once per build (one translation unit per robot, Release flags) and linked by
# the simulation example, bench_rd_vs_fd and the tests, which see them as extern templates
# (reference_controllers.hpp). They are compiled with the strict header flags (-fno-exceptions
# -fno-rtti -Wall -Wextra -Werror -Wpedantic -Wshadow): this build (Clang 14 from scripts/test.sh)
# is the strict check of the whole controller stack with that compiler (tests/headers checks the
# rest, and GCC's side: the biped's RD controller).
set(_objs)
foreach(_robot Biped Humanoid)
  add_library(spwbc_reference_controllers_${_robot} OBJECT reference_controllers.cpp)
  target_link_libraries(spwbc_reference_controllers_${_robot} PRIVATE spwbc::spwbc)
  target_compile_definitions(spwbc_reference_controllers_${_robot} PRIVATE SPWBC_REFERENCE_ROBOT=${_robot})
  # the simulation example's controller interface (examples/sim/sim_controllers.hpp): its factories
  # are defined in these translation units
  target_include_directories(spwbc_reference_controllers_${_robot} PRIVATE ${PROJECT_SOURCE_DIR}/examples/sim)
  target_compile_options(spwbc_reference_controllers_${_robot} PRIVATE ${SPWBC_WARNINGS} -fno-exceptions -fno-rtti
                         -Wpedantic -Wshadow)
  list(APPEND _objs $<TARGET_OBJECTS:spwbc_reference_controllers_${_robot}>)
endforeach()
add_library(spwbc_reference_estimator OBJECT reference_estimator.cpp)
target_link_libraries(spwbc_reference_estimator PRIVATE spwbc::spwbc)
target_compile_options(spwbc_reference_estimator PRIVATE ${SPWBC_WARNINGS} -fno-exceptions -fno-rtti -Wpedantic -Wshadow)
list(APPEND _objs $<TARGET_OBJECTS:spwbc_reference_estimator>)
add_library(spwbc_reference_controllers STATIC ${_objs})
target_include_directories(spwbc_reference_controllers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spwbc_reference_controllers PUBLIC spwbc::spwbc)
