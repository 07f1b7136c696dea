# spwbc_codegen: MJCF (or URDF + loop file) -> one fixed-size spwbc header (docs/model.md).
# Needs MuJoCo's parser (libmujoco-dev); installed with the package, next to spwbcGenerateModel.cmake.
if(TARGET mujoco::mujoco)
  add_executable(spwbc_codegen spwbc_codegen.cpp)
  target_link_libraries(spwbc_codegen PRIVATE mujoco::mujoco Eigen3::Eigen)
  target_compile_features(spwbc_codegen PRIVATE cxx_std_20)
  target_compile_options(spwbc_codegen PRIVATE ${SPWBC_WARNINGS})
  install(TARGETS spwbc_codegen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "spwbc: MuJoCo not found, spwbc_codegen is not built")
endif()
