# Loop constraints and forward closed-loop kinematics against MuJoCo 2.2.2 (label `mujoco`) on
# models/biped.xml: efc_J rows of the four <connect> equalities, and the settled passive joints.
find_package(mujoco REQUIRED CONFIG)
# Debian's libmujoco-dev exports a non-existent include directory (see tests/mujoco): drop it.
get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
if(_mj_inc)
  set(_mj_inc_ok)
  foreach(_dir IN LISTS _mj_inc)
    if(EXISTS "${_dir}")
      list(APPEND _mj_inc_ok "${_dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_inc_ok}")
endif()
spwbc_add_gtest(test_loops_mujoco SOURCES test_loops_mujoco.cpp LABELS mujoco LIBS mujoco::mujoco)
