find_package(benchmark REQUIRED CONFIG)
# Every benchmarks/bench_*.cpp becomes an executable of the same name.
file(GLOB SPWBC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${SPWBC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE spwbc::spwbc benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${SPWBC_WARNINGS} -O3)
endforeach()

# bench_rd_vs_fd links the reference controllers compiled once per build
# (examples/reference_controllers) and the example's robot table (examples/sim/sim_robots.hpp).
if(TARGET bench_rd_vs_fd)
  if(SPWBC_BUILD_EXAMPLES)
    target_link_libraries(bench_rd_vs_fd PRIVATE spwbc_reference_controllers)
    target_include_directories(bench_rd_vs_fd PRIVATE ${PROJECT_SOURCE_DIR}/examples/sim ${PROJECT_SOURCE_DIR}/examples
      ${PROJECT_SOURCE_DIR}/tools)
    target_compile_definitions(bench_rd_vs_fd PRIVATE SPWBC_BIPED_MJCF="${PROJECT_SOURCE_DIR}/models/biped.xml"
      SPWBC_HUMANOID_MJCF="${PROJECT_SOURCE_DIR}/models/humanoid.xml")
  else()
    set_target_properties(bench_rd_vs_fd PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endif()
# bench_estimation takes the filter (BloeschEkf<2>) from the same library.
if(TARGET bench_estimation)
  target_link_libraries(bench_estimation PRIVATE spwbc_reference_controllers)
endif()
# bench_dynamics times MuJoCo's corresponding stages side by side when MuJoCo is available.
if(TARGET mujoco::mujoco)
  target_link_libraries(bench_dynamics PRIVATE mujoco::mujoco)
  target_compile_definitions(bench_dynamics PRIVATE SPWBC_BENCH_MUJOCO SPWBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(bench_dynamics PRIVATE ${PROJECT_SOURCE_DIR}/examples)
endif()
# bench_dynamics also times the biped with run-time-axis joints (tests/common/biped_runtime_axis_tree.hpp).
target_include_directories(bench_dynamics PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
