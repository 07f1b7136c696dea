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
