# Every examples/*.cpp becomes an executable of the same name.
file(GLOB SPWBC_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${SPWBC_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE spwbc::spwbc)
  target_compile_options(${name} PRIVATE ${SPWBC_WARNINGS})
endforeach()

# The MuJoCo backend of the hardware interface (INTERFACE target spwbc_sim, only with MuJoCo).
add_subdirectory(sim)
# firmware_loop runs a reference controller: linked from the library compiled once per build.
target_link_libraries(firmware_loop PRIVATE spwbc_reference_controllers)
# model_error (Table III on a recorded run) replays the record through the biped's FD-WBC.
target_link_libraries(model_error PRIVATE spwbc_reference_controllers)
target_include_directories(model_error PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(SPWBC_BUILD_TESTS)
  # Statuses and commands only (exit code); the loop's timing is reported, never asserted.
  add_test(NAME firmware_loop_quick COMMAND firmware_loop --ticks 2000)
  set_tests_properties(firmware_loop_quick PROPERTIES LABELS "example;quick" TIMEOUT 300)
endif()
