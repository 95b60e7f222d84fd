# clickgo_warnings: an INTERFACE target every ClickGo target links (PRIVATE).
add_library(clickgo_warnings INTERFACE)
target_compile_options(clickgo_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(CLICKGO_WERROR)
  target_compile_options(clickgo_warnings INTERFACE -Werror)
endif()
if(CLICKGO_ASAN)
  target_compile_options(clickgo_warnings INTERFACE -fsanitize=address -fno-omit-frame-pointer)
  target_link_options(clickgo_warnings INTERFACE -fsanitize=address)
endif()
if(CLICKGO_UBSAN)
  target_compile_options(clickgo_warnings INTERFACE -fsanitize=undefined -fno-omit-frame-pointer)
  target_link_options(clickgo_warnings INTERFACE -fsanitize=undefined)
endif()

# Folders guarded so the tree builds while parts are still being written.
macro(clickgo_add_subdirectory_if_present dir)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endmacro()
