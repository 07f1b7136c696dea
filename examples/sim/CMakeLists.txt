# examples/sim: the MuJoCo backend (header-only, mujoco_backend.hpp) of the hardware interface,
# as the INTERFACE target spwbc_sim (spwbc + mujoco::mujoco + this directory on the include path).
# Only when MuJoCo is installed (Debian: libmujoco-dev 2.2.2).
find_package(mujoco CONFIG QUIET)
if(NOT mujoco_FOUND)
  message(STATUS "MuJoCo not found: examples/sim (spwbc_sim) is not built")
  return()
endif()

# Debian's libmujoco-dev 2.2.2 exports the non-existent /usr/include/libqhull_r/ in mujoco::mujoco's
# include directories (see tests/mujoco/CMakeLists.txt); drop non-existent entries.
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

add_library(spwbc_sim INTERFACE)
target_include_directories(spwbc_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spwbc_sim INTERFACE spwbc::spwbc mujoco::mujoco)
target_compile_definitions(spwbc_sim INTERFACE SPWBC_BIPED_MJCF="${PROJECT_SOURCE_DIR}/models/biped.xml")
