# spwbc_generate_model(TARGET <tgt> MJCF <model.xml> | URDF <model.urdf> [LOOPS <loops.txt>]
#                      [HEADER <name.hpp>] [NAMESPACE <ns>] [SERIAL <joint>...] [PARALLEL <joint>...])
#
# Generates one fixed-size spwbc header from a MuJoCo MJCF model (or a URDF plus a loop side file)
# with spwbc_codegen, at build time, into <build>/spwbc_generated/<tgt>/, and adds that directory to
# <tgt>'s include path: `#include "<name.hpp>"` (default: the model file's name with .hpp). The
# header is regenerated whenever the model file, the loop file or the generator changes. NAMESPACE
# defaults to the MuJoCo model name; SERIAL / PARALLEL override the Serial/Parallel rule per joint.
# See docs/model.md ("Bring your own robot").
set(_SPWBC_GENERATE_MODEL_DIR "${CMAKE_CURRENT_LIST_DIR}")

function(spwbc_generate_model)
  cmake_parse_arguments(ARG "" "TARGET;MJCF;URDF;LOOPS;HEADER;NAMESPACE" "SERIAL;PARALLEL" ${ARGN})
  if(NOT ARG_TARGET OR NOT TARGET ${ARG_TARGET})
    message(FATAL_ERROR "spwbc_generate_model: TARGET must name an existing target")
  endif()
  set(model ${ARG_MJCF})
  if(ARG_URDF)
    set(model ${ARG_URDF})
  endif()
  if(NOT model)
    message(FATAL_ERROR "spwbc_generate_model: MJCF <file.xml> or URDF <file.urdf> is required")
  endif()
  get_filename_component(model "${model}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  if(NOT ARG_HEADER)
    get_filename_component(stem "${model}" NAME_WE)
    set(ARG_HEADER "${stem}.hpp")
  endif()
  # The generator: the in-tree target (SPWBC_CODEGEN_TARGET, set by spwbc's own build, which may
  # define it later in the configure step), else the installed executable next to this package.
  if(NOT SPWBC_CODEGEN_TARGET AND TARGET spwbc_codegen)
    set(SPWBC_CODEGEN_TARGET spwbc_codegen)
  endif()
  if(SPWBC_CODEGEN_TARGET)
    set(gen $<TARGET_FILE:${SPWBC_CODEGEN_TARGET}>)
    set(gen_dep ${SPWBC_CODEGEN_TARGET})
  else()
    find_program(SPWBC_CODEGEN_EXECUTABLE spwbc_codegen
                 HINTS "${_SPWBC_GENERATE_MODEL_DIR}/../../../bin" "${_SPWBC_GENERATE_MODEL_DIR}/../bin")
    if(NOT SPWBC_CODEGEN_EXECUTABLE)
      message(FATAL_ERROR "spwbc_generate_model: spwbc_codegen not found (build spwbc with MuJoCo, or set SPWBC_CODEGEN_EXECUTABLE)")
    endif()
    set(gen ${SPWBC_CODEGEN_EXECUTABLE})
    set(gen_dep ${SPWBC_CODEGEN_EXECUTABLE})
  endif()
  set(args)
  set(deps ${model} ${gen_dep})
  if(ARG_NAMESPACE)
    list(APPEND args --namespace ${ARG_NAMESPACE})
  endif()
  if(ARG_LOOPS)
    get_filename_component(loops "${ARG_LOOPS}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND args --loops ${loops})
    list(APPEND deps ${loops})
  endif()
  if(ARG_SERIAL)
    list(JOIN ARG_SERIAL "," s)
    list(APPEND args --serial ${s})
  endif()
  if(ARG_PARALLEL)
    list(JOIN ARG_PARALLEL "," p)
    list(APPEND args --parallel ${p})
  endif()
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/spwbc_generated/${ARG_TARGET})
  set(out ${out_dir}/${ARG_HEADER})
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND ${gen} ${model} ${out} ${args}
    DEPENDS ${deps}
    COMMENT "spwbc_codegen: ${ARG_HEADER} from ${model}"
    VERBATIM)
  target_sources(${ARG_TARGET} PRIVATE ${out})
  target_include_directories(${ARG_TARGET} PRIVATE ${out_dir})
endfunction()
