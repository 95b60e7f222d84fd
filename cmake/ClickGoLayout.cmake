# The install layout (GNUInstallDirs) and the resource lookup that follows it.
#
# Programs find their resources at CLICKGO_RESOURCE_RELDIR relative to their own directory
# (clickgo::core::resourceDir()): ../share/clickgo for bin/ -> share/clickgo. The build tree
# has the same shape: BUILD/bin holds the programs and BUILD/share/clickgo is a link to the
# source tree's resources/, so the same relative path works there without any absolute path
# compiled in.
include(GNUInstallDirs)
set(CLICKGO_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/clickgo)
set(CLICKGO_INSTALL_DOCDIR ${CMAKE_INSTALL_DATADIR}/doc)
file(RELATIVE_PATH CLICKGO_RESOURCE_RELDIR /prefix/${CMAKE_INSTALL_BINDIR}
  /prefix/${CLICKGO_INSTALL_DATADIR})
file(RELATIVE_PATH _clickgo_build_reldir ${CLICKGO_RUNTIME_DIR}
  ${CMAKE_BINARY_DIR}/${CLICKGO_INSTALL_DATADIR})
if(NOT _clickgo_build_reldir STREQUAL CLICKGO_RESOURCE_RELDIR)
  message(FATAL_ERROR "the build tree's bin/ and ${CLICKGO_INSTALL_DATADIR} must mirror the "
    "install layout (${_clickgo_build_reldir} vs ${CLICKGO_RESOURCE_RELDIR})")
endif()
get_filename_component(_clickgo_share_parent ${CMAKE_BINARY_DIR}/${CLICKGO_INSTALL_DATADIR}
  DIRECTORY)
file(MAKE_DIRECTORY ${_clickgo_share_parent})
if(NOT EXISTS ${CMAKE_BINARY_DIR}/${CLICKGO_INSTALL_DATADIR})
  file(CREATE_LINK ${CLICKGO_RESOURCE_DIR} ${CMAKE_BINARY_DIR}/${CLICKGO_INSTALL_DATADIR}
    SYMBOLIC)
endif()

# No absolute source or build path in any binary: __FILE__ (Fast DDS's log macros, asserts)
# is written relative to the tree it comes from.
add_compile_options(-ffile-prefix-map=${CMAKE_SOURCE_DIR}/=
  -ffile-prefix-map=${CMAKE_BINARY_DIR}/=)

# Debian's hardening (what dpkg-buildflags gives a package, lintian checks it): the build
# tree's programs are the packaged ones. Debian's gcc already makes PIE executables.
option(CLICKGO_HARDENING "Fortify, stack protector, relro and bind-now" ON)
if(CLICKGO_HARDENING AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fstack-protector-strong)
  add_compile_definitions($<$<NOT:$<CONFIG:Debug>>:_FORTIFY_SOURCE=2>)
  add_link_options(LINKER:-z,relro LINKER:-z,now)
endif()
