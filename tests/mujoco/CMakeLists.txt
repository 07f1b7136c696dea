# Cross-checks against MuJoCo 2.2.2 (label `mujoco`) on models/biped.xml.
find_package(mujoco REQUIRED CONFIG)

# Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ in mujoco::mujoco's include
# directories although no header there is needed (it belongs to libqhull-dev, not a dependency);
# CMake refuses imported targets with non-existent include paths, so drop those.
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

spwbc_add_gtest(test_mujoco_dynamics
  SOURCES test_mujoco_dynamics.cpp
  LABELS mujoco
  LIBS mujoco::mujoco)
