# examples/sim: the MuJoCo backend (header-only, mujoco_backend.hpp) of the hardware interface,
# as the INTERFACE target spwbc_sim (spwbc + mujoco::mujoco + the reference controllers + this
# directory on the include path). Only when MuJoCo is installed (Debian: libmujoco-dev 2.2.2).
if(NOT TARGET mujoco::mujoco)
  message(STATUS "MuJoCo not found: examples/sim (spwbc_sim) is not built")
  return()
endif()

add_library(spwbc_sim INTERFACE)
target_include_directories(spwbc_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spwbc_sim INTERFACE spwbc::spwbc mujoco::mujoco spwbc_reference_controllers)
target_compile_definitions(spwbc_sim INTERFACE SPWBC_BIPED_MJCF="${PROJECT_SOURCE_DIR}/models/biped.xml"
  SPWBC_HUMANOID_MJCF="${PROJECT_SOURCE_DIR}/models/humanoid.xml")

# The example biped_sim: standing, sway / squat tracking and the paper's ball disturbances under
# RD-WBC, FD-WBC or DMC, for each reference robot. The controllers come compiled from
# spwbc_reference_controllers (examples/reference_controllers), so an edit of the example does not
# recompile them; so do their factories behind the run-time interface sim_controllers.hpp, so the
# example never instantiates a controller class. --walk runs the locomotion planner.
# --render: headless frames from MuJoCo's renderer on an EGL context (render.hpp), when EGL is found.
find_package(OpenGL QUIET COMPONENTS EGL)
add_library(spwbc_sim_render STATIC render.cpp)
target_link_libraries(spwbc_sim_render PRIVATE mujoco::mujoco)
target_compile_options(spwbc_sim_render PRIVATE ${SPWBC_WARNINGS})
target_compile_features(spwbc_sim_render PRIVATE cxx_std_20)
if(TARGET OpenGL::EGL)
  target_link_libraries(spwbc_sim_render PRIVATE OpenGL::EGL)
  target_compile_definitions(spwbc_sim_render PRIVATE SPWBC_SIM_RENDER)
else()
  message(STATUS "EGL not found: biped_sim --render is not available (apt install libegl-dev)")
endif()
add_executable(biped_sim biped_sim.cpp)
target_link_libraries(biped_sim PRIVATE spwbc_sim spwbc_sim_render)
target_compile_options(biped_sim PRIVATE ${SPWBC_WARNINGS})

# A few seconds of simulation (standing, one sway period, one sagittal push): exit code 0 = the
# robot stayed up and (--check-estimate) the state estimator's errors against MuJoCo's free joint
# stayed within docs/estimation.md's bounds. Label `mujoco` (needs MuJoCo, like tests/mujoco).
if(SPWBC_BUILD_TESTS)
  foreach(_ctrl rd fd dmc)
    add_test(NAME biped_sim_quick_${_ctrl} COMMAND biped_sim --quick --check-estimate --controller ${_ctrl})
    set_tests_properties(biped_sim_quick_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 300)
    add_test(NAME humanoid_sim_quick_${_ctrl} COMMAND biped_sim --robot humanoid --quick --check-estimate --controller ${_ctrl})
    set_tests_properties(humanoid_sim_quick_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 300)
    add_test(NAME humanoid_walk_quick_${_ctrl} COMMAND biped_sim --robot humanoid --walk --quick --check-estimate --controller ${_ctrl})
    set_tests_properties(humanoid_walk_quick_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 300)
    # Compute delay (docs/simulation.md): the quick scenario with commands reaching the drives
    # after 4 x the measured tick time; exit code 0 = stayed up.
    add_test(NAME biped_sim_delay_${_ctrl} COMMAND biped_sim --quick --compute-delay 4 --controller ${_ctrl})
    set_tests_properties(biped_sim_delay_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 300)
    # Walking (docs/locomotion.md): 0.5 m/s for 3.5 s on the state estimator; exit code 0 = stayed
    # up, the mean forward speed of the second half is within 30 % of the command and the estimate
    # within its bounds (--check-estimate).
    add_test(NAME biped_walk_quick_${_ctrl} COMMAND biped_sim --walk --quick --check-estimate --controller ${_ctrl})
    set_tests_properties(biped_walk_quick_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 300)
    # The whole locomotion profile (walk → fast walk → run with flight phases → stop, 21 s) on the
    # estimator: exit code 0 = stayed up and each segment's mean speed within 10 % of its command
    # (measured: the walk 1 % and the fast walk 7 % below, the run 2 % below; without the
    # planner's velocity integral the run is 10-11 % below) (4-6 s each).
    add_test(NAME biped_walk_profile_${_ctrl} COMMAND biped_sim --walk --speed-tolerance 0.1 --controller ${_ctrl})
    set_tests_properties(biped_walk_profile_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 600)
    # Walking while turning: 0.5 m/s at 0.3 rad/s for 6 s on the estimator; exit code 0 = stayed
    # up and the mean forward speed within 10 % of the command.
    add_test(NAME biped_walk_turn_${_ctrl} COMMAND biped_sim --walk-speed 0.5 --yaw-rate 0.3 --duration 6
                                                   --speed-tolerance 0.1 --controller ${_ctrl})
    set_tests_properties(biped_walk_turn_${_ctrl} PROPERTIES LABELS mujoco TIMEOUT 300)
    # The soak (docs/reliability.md): 15 simulated minutes of standing after the Fig. 7 pushes and
    # the 20 drops, on the state estimator; exit code 0 = stayed up. Several minutes of CPU each, so
    # a local check outside CI: ctest --test-dir build -C soak -L soak
    add_test(NAME biped_sim_soak_${_ctrl} COMMAND biped_sim --duration 900 --controller ${_ctrl} CONFIGURATIONS soak)
    set_tests_properties(biped_sim_soak_${_ctrl} PROPERTIES LABELS "mujoco;soak" TIMEOUT 3600)
  endforeach()
  # The humanoid through its first two Fig. 9 drops (20 s of the schedule, ≈ 17 s of CPU) on the
  # estimator: exit code 0 = stayed up and the estimate within its bounds. The quick runs stop
  # before the drops; with the arm posture a level below the body task the humanoid fell at the
  # first one (16.39 s).
  add_test(NAME humanoid_sim_drops_rd COMMAND biped_sim --robot humanoid --duration 20 --check-estimate --controller rd)
  set_tests_properties(humanoid_sim_drops_rd PROPERTIES LABELS mujoco TIMEOUT 300)
  # The MPC off the control tick (the planner's external MPC), its solutions used 10 ticks (one MPC
  # period) after their measurement: the humanoid's quick walk, exit code 0 = stayed up, the speed
  # within 30 % of the command and the estimate within its bounds.
  add_test(NAME humanoid_walk_quick_mpc_latency_rd
           COMMAND biped_sim --robot humanoid --walk --quick --check-estimate --mpc-latency 10 --controller rd)
  set_tests_properties(humanoid_walk_quick_mpc_latency_rd PROPERTIES LABELS mujoco TIMEOUT 300)
  # one closed-loop run per formulation, both robots, standing and walking: also run under ASan +
  # UBSan by `SPWBC_SANITIZE_SIM=1 scripts/test_sanitizers.sh` (label `sanitizers_sim`)
  set_tests_properties(biped_walk_quick_rd humanoid_sim_quick_fd biped_sim_quick_dmc PROPERTIES LABELS "mujoco;sanitizers_sim")
  # --render (headless, EGL): 0.4 s of standing at 10 frames/s; exit code 0 = every frame drawn and
  # written. Only where EGL is found (rendering stays optional).
  if(TARGET OpenGL::EGL)
    add_test(NAME biped_sim_render COMMAND biped_sim --duration 0.4 --no-disturbances --render ${CMAKE_CURRENT_BINARY_DIR}/render_test --render-fps 10)
    set_tests_properties(biped_sim_render PROPERTIES LABELS mujoco TIMEOUT 300)
  endif()
endif()
