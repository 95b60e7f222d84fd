# DDS types of SPEC §5: generated at build time by fastddsgen 2.3 into the clickgo_idl target.
# Only shared/transport links it (PRIVATE); nothing else sees the generated types.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(CLICKGO_FASTDDSGEN fastddsgen REQUIRED)

set(CLICKGO_IDL_FILES common robots telemetry commands)
set(CLICKGO_IDL_GEN_DIR ${CMAKE_BINARY_DIR}/gen/idl)
# fastddsgen refuses an output directory that does not exist.
file(MAKE_DIRECTORY ${CLICKGO_IDL_GEN_DIR})

set(idl_sources)
set(idl_outputs)
foreach(name IN LISTS CLICKGO_IDL_FILES)
  list(APPEND idl_sources ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  list(APPEND idl_outputs
    ${CLICKGO_IDL_GEN_DIR}/${name}.h ${CLICKGO_IDL_GEN_DIR}/${name}.cxx
    ${CLICKGO_IDL_GEN_DIR}/${name}PubSubTypes.h ${CLICKGO_IDL_GEN_DIR}/${name}PubSubTypes.cxx)
endforeach()

# One invocation for every file: the included common.idl is generated once.
add_custom_command(
  OUTPUT ${idl_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CLICKGO_IDL_GEN_DIR}
  COMMAND ${CLICKGO_FASTDDSGEN} -replace -d ${CLICKGO_IDL_GEN_DIR} -I ${CMAKE_CURRENT_SOURCE_DIR}
          ${idl_sources}
  DEPENDS ${idl_sources}
  COMMENT "fastddsgen: generating the ClickGo DDS types"
  VERBATIM)

set(idl_cxx ${idl_outputs})
list(FILTER idl_cxx INCLUDE REGEX "\\.cxx$")
add_library(clickgo_idl STATIC ${idl_cxx})
set_target_properties(clickgo_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code: its own warnings are not ours to fix.
target_compile_options(clickgo_idl PRIVATE -w)
target_include_directories(clickgo_idl SYSTEM PUBLIC ${CLICKGO_IDL_GEN_DIR})
target_link_libraries(clickgo_idl PUBLIC fastrtps fastcdr)
clickgo_add_subdirectory_if_present(ros2)
