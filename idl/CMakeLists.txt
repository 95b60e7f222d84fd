# ClickGo's DDS types (docs/AGENT.md, docs/PROTOCOL.md): generated at build time by fastddsgen 2.3.
# Only shared/transport links it (PRIVATE); nothing else sees the generated types.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(CLICKGO_FASTDDSGEN fastddsgen REQUIRED)

# clickgo_idl_library(TARGET GEN_DIR COMMENT NAME...): a static library of the types that
# fastddsgen generates from NAME.idl in this folder (one invocation for every file, so an
# included file is generated once), its headers under GEN_DIR.
function(clickgo_idl_library target gen_dir comment)
  # fastddsgen refuses an output directory that does not exist.
  file(MAKE_DIRECTORY ${gen_dir})
  set(sources)
  set(outputs)
  foreach(name IN LISTS ARGN)
    list(APPEND sources ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
    list(APPEND outputs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx
                        ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}PubSubTypes.cxx)
  endforeach()
  # Bounds the sequences the generated code would size from the wire (bound_sequences.cmake).
  set(bound_commands)
  foreach(name IN LISTS ARGN)
    list(APPEND bound_commands COMMAND ${CMAKE_COMMAND} -DFILE=${gen_dir}/${name}.cxx -P
         ${CMAKE_SOURCE_DIR}/idl/bound_sequences.cmake)
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${CLICKGO_FASTDDSGEN} -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}
            ${sources}
    ${bound_commands}
    DEPENDS ${sources} ${CMAKE_SOURCE_DIR}/idl/bound_sequences.cmake
    COMMENT "fastddsgen: ${comment}"
    VERBATIM)
  set(cxx ${outputs})
  list(FILTER cxx INCLUDE REGEX "\\.cxx$")
  add_library(${target} STATIC ${cxx})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # Generated code: its own warnings are not ours to fix.
  target_compile_options(${target} PRIVATE -w)
  target_include_directories(${target} SYSTEM PUBLIC ${gen_dir})
  target_link_libraries(${target} PUBLIC fastrtps fastcdr)
endfunction()

clickgo_idl_library(clickgo_idl ${CMAKE_BINARY_DIR}/gen/idl "generating the ClickGo DDS types"
  common robots telemetry commands)
clickgo_add_subdirectory_if_present(ros2)
