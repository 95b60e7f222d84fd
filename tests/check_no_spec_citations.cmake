# Fails when a file of the source tree cites the old out-of-repo specification by section
# ("SPEC" followed by a section sign), which nobody who has only this repository can follow.
# The contract lives in docs/CONTRACT.md; cite it as "docs/CONTRACT.md §Section name".
#
#   cmake -DROOT=<source dir> -P check_no_spec_citations.cmake
#
# Skipped: .git, every top-level directory whose name starts with "build" or that holds a
# CMakeCache.txt (build trees), and binary files by extension.

if(NOT ROOT OR NOT IS_DIRECTORY "${ROOT}")
  message(FATAL_ERROR "check_no_spec_citations: ROOT='${ROOT}' is not a directory")
endif()

# Built from two parts so that this file does not match itself.
string(CONCAT pattern "SP" "EC §")

file(GLOB top LIST_DIRECTORIES true RELATIVE "${ROOT}" "${ROOT}/*" "${ROOT}/.*")
set(files "")
foreach(entry IN LISTS top)
  set(path "${ROOT}/${entry}")
  if(entry STREQUAL ".git" OR entry MATCHES "^build")
    continue()
  endif()
  if(IS_DIRECTORY "${path}")
    if(EXISTS "${path}/CMakeCache.txt")
      continue()
    endif()
    file(GLOB_RECURSE sub LIST_DIRECTORIES false "${path}/*")
    list(APPEND files ${sub})
  else()
    list(APPEND files "${path}")
  endif()
endforeach()

set(binary_ext "\\.(png|jpe?g|gif|bmp|tiff?|ico|pdf|gz|xz|zst|zip|tar|so|a|o|bin|mp4|h264|der|p7s)$")
set(checked 0)
set(offenders "")
foreach(f IN LISTS files)
  string(TOLOWER "${f}" lower)
  if(lower MATCHES "${binary_ext}")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  file(READ "${f}" content)
  string(FIND "${content}" "${pattern}" at)
  if(at GREATER_EQUAL 0)
    file(STRINGS "${f}" lines ENCODING UTF-8 REGEX "${pattern}")
    file(RELATIVE_PATH rel "${ROOT}" "${f}")
    foreach(line IN LISTS lines)
      string(APPEND offenders "  ${rel}: ${line}\n")
    endforeach()
  endif()
endforeach()

if(checked EQUAL 0)
  message(FATAL_ERROR "check_no_spec_citations: no file found under ${ROOT}")
endif()
if(offenders)
  message(FATAL_ERROR
          "Citations of the out-of-repo specification (point to docs/CONTRACT.md instead):\n"
          "${offenders}")
endif()
message(STATUS "check_no_spec_citations: ${checked} files, no citation of the old specification")
