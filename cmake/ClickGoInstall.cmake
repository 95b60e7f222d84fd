# install() rules and the Debian packages (CPack DEB): clickgo-agent, clickgo-console,
# clickgo-tools. `cpack -G DEB` in a build tree (scripts/package.sh does it) writes them to
# CPACK_PACKAGE_DIRECTORY (default BUILD/packages). Why CPack and not debhelper, the layout
# and the remaining lintian tags: docs/INSTALL.md.
# cpack (and `make install`) install what is built and build nothing: scripts/package.sh
# builds the packaged programs first, and the tests run on a built tree.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)
set(_deb ${CMAKE_SOURCE_DIR}/cmake/debian)
set(_res ${CLICKGO_RESOURCE_DIR})

# ----- programs -----
# The packages of what this tree builds (no console package with -DCLICKGO_BUILD_CONSOLE=OFF).
set(_components agent tools)
if(TARGET clickgo-console)
  set(_components agent console tools)
endif()
set(_agent_programs clickgo-agent clickgo-agent-probe)
set(_console_programs clickgo-console)
set(_tools_programs clickgo-project clickgo-calibrate clickgo-bench)
foreach(component IN LISTS _components)
  foreach(program IN LISTS _${component}_programs)
    if(TARGET ${program})
      install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        COMPONENT ${component})
    endif()
  endforeach()
endforeach()

# ----- man pages, from each program's --help (cmake/ClickGoManPage.cmake) -----
set(_summary_clickgo-agent "the ClickGo robot agent (simulator or hardware) over DDS")
set(_summary_clickgo-agent-probe "measure the ClickGo agent's latency, CPU, memory and video")
set(_summary_clickgo-console "the ClickGo operator console")
set(_summary_clickgo-project "map pixels to floor points and back for a ClickGo robot file")
set(_summary_clickgo-calibrate "calibrate a camera from checkerboard pictures")
set(_summary_clickgo-bench "run the ClickGo navigation trials on the simulator")
foreach(component IN LISTS _components)
  foreach(program IN LISTS _${component}_programs)
    if(TARGET ${program})
      string(TOUPPER ${program} _upper)
      set(_page ${CMAKE_BINARY_DIR}/man/${program}.1)
      install(CODE "execute_process(COMMAND \${CMAKE_COMMAND}
          -DPROGRAM=$<TARGET_FILE:${program}> -DNAME=${program} -DNAME_UPPER=${_upper}
          \"-DSUMMARY=${_summary_${program}}\" -DVERSION=${PROJECT_VERSION} -DOUT=${_page}
          -P ${CMAKE_SOURCE_DIR}/cmake/ClickGoManPage.cmake RESULT_VARIABLE _rc)
        if(NOT _rc EQUAL 0)
          message(FATAL_ERROR \"no man page for ${program}\")
        endif()" COMPONENT ${component})
      install(FILES ${_page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT ${component})
    endif()
  endforeach()
endforeach()

# ----- resources: /usr/share/clickgo (the agent's package; the tools recommend it) -----
install(DIRECTORY ${_res}/robots ${_res}/worlds ${_res}/nav ${_res}/hardware ${_res}/links
  ${_res}/qos DESTINATION ${CLICKGO_INSTALL_DATADIR} COMPONENT agent)

# ----- the robot's files: /etc/clickgo (conffiles) -----
# Absolute, as the unit and the packages expect it whatever the prefix.
set(CLICKGO_INSTALL_CONFDIR /etc/clickgo CACHE PATH "Where the robot's files go")
install(FILES ${_res}/etc/agent.conf DESTINATION ${CLICKGO_INSTALL_CONFDIR} COMPONENT agent)
install(FILES ${_res}/robots/webot.yaml DESTINATION ${CLICKGO_INSTALL_CONFDIR}
  RENAME robot.yaml COMPONENT agent)
install(FILES ${_res}/robots/webot_camera.yaml DESTINATION ${CLICKGO_INSTALL_CONFDIR}
  COMPONENT agent)
install(FILES ${_res}/hardware/turtlebot4.yaml DESTINATION ${CLICKGO_INSTALL_CONFDIR}
  RENAME hardware.yaml COMPONENT agent)
set(_conffiles agent.conf robot.yaml webot_camera.yaml hardware.yaml)

# ----- the service -----
# Debian 12 keeps packaged units in /lib/systemd/system (lintian: systemd-service-file-outside-lib).
set(CLICKGO_SYSTEMD_UNITDIR /lib/systemd/system CACHE STRING "Where the systemd unit goes")
install(FILES ${_res}/systemd/clickgo-agent.service DESTINATION ${CLICKGO_SYSTEMD_UNITDIR}
  COMPONENT agent)

# ----- the console in the desktop's menu -----
if(TARGET clickgo-console)
  install(FILES ${_res}/desktop/clickgo-console.desktop
    DESTINATION ${CMAKE_INSTALL_DATADIR}/applications COMPONENT console)
  install(FILES ${_res}/icons/clickgo.png
    DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/128x128/apps
    RENAME clickgo-console.png COMPONENT console)
endif()

# ----- docs: /usr/share/doc/<package>/ with copyright and changelog.Debian.gz -----
set(_agent_docs README.md docs/AGENT.md docs/HARDWARE.md docs/SECURITY.md
  docs/LINK.md docs/PROTOCOL.md docs/LICENSES.md)
set(_console_docs README.md docs/CONSOLE.md docs/LICENSES.md)
set(_tools_docs README.md docs/CALIBRATE.md docs/LICENSES.md)
file(STRINGS ${CMAKE_SOURCE_DIR}/LICENSE _license_lines)
set(CLICKGO_LICENSE_TEXT "")
set(_past_header FALSE)
foreach(line IN LISTS _license_lines)
  if(line MATCHES "^Redistribution")
    set(_past_header TRUE)
  endif()
  if(_past_header)
    if(line STREQUAL "")
      string(APPEND CLICKGO_LICENSE_TEXT " .\n")
    else()
      string(APPEND CLICKGO_LICENSE_TEXT " ${line}\n")
    endif()
  endif()
endforeach()
string(STRIP "${CLICKGO_LICENSE_TEXT}" CLICKGO_LICENSE_TEXT)
set(CLICKGO_LICENSE_TEXT " ${CLICKGO_LICENSE_TEXT}")
set(CPACK_PACKAGE_CONTACT "ClickGo developers <clickgo@example.org>")
set(CLICKGO_DEB_VERSION ${PROJECT_VERSION}-1)
# The date of the last commit keeps the packages reproducible; the configure time otherwise.
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} log -1 --format=%cD
  OUTPUT_VARIABLE CLICKGO_DEB_DATE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CLICKGO_DEB_DATE)
  string(TIMESTAMP CLICKGO_DEB_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
endif()
find_program(CLICKGO_GZIP gzip)
foreach(component IN LISTS _components)
  set(CLICKGO_DEB_PACKAGE clickgo-${component})
  set(_gen ${CMAKE_BINARY_DIR}/debian/${CLICKGO_DEB_PACKAGE})
  configure_file(${_deb}/copyright.in ${_gen}/copyright @ONLY)
  configure_file(${_deb}/changelog.in ${_gen}/changelog.Debian @ONLY)
  set(_docdir ${CLICKGO_INSTALL_DOCDIR}/${CLICKGO_DEB_PACKAGE})
  list(TRANSFORM _${component}_docs PREPEND ${CMAKE_SOURCE_DIR}/ OUTPUT_VARIABLE _docs)
  install(FILES ${_docs} ${_gen}/copyright DESTINATION ${_docdir} COMPONENT ${component})
  if(component STREQUAL "agent")
    # The service's guide (lintian: an INSTALL file is for building from source).
    install(FILES ${CMAKE_SOURCE_DIR}/docs/INSTALL.md DESTINATION ${_docdir} RENAME SERVICE.md
      COMPONENT agent)
  endif()
  if(CLICKGO_GZIP)
    # gzip -9n: no name nor time stamp in the file (Debian policy, lintian).
    install(CODE "execute_process(COMMAND ${CLICKGO_GZIP} -9nc ${_gen}/changelog.Debian
      OUTPUT_FILE ${_gen}/changelog.Debian.gz)" COMPONENT ${component})
    install(FILES ${_gen}/changelog.Debian.gz DESTINATION ${_docdir} COMPONENT ${component})
  endif()
endforeach()

# ----- CPack: one .deb per component -----
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME clickgo)
set(CPACK_PACKAGE_VENDOR "the ClickGo authors")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/packages CACHE PATH "Where cpack writes")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_SOURCE_DIR}/LICENSE)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL ${_components})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_AGENT_PACKAGE_NAME clickgo-agent)
set(CPACK_DEBIAN_AGENT_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_AGENT_PACKAGE_DEPENDS "adduser, init-system-helpers (>= 1.52)")
set(CPACK_COMPONENT_AGENT_DESCRIPTION "ClickGo robot agent (click-to-go navigation over DDS)
The robot side of ClickGo: clickgo-agent drives a robot to the point an
operator clicks on its camera picture, with MRPT reactive navigation on
odometry and lidar, and talks to the consoles over Fast DDS. It runs as the
systemd service clickgo-agent.service (user clickgo, groups dialout and
video) with its files in /etc/clickgo; as installed it runs the built-in
simulator so that a console can drive it at once. Also clickgo-agent-probe
(the agent's figures) and the robot, world, hardware, navigator and link
presets in /usr/share/clickgo.")
set(CPACK_DEBIAN_CONSOLE_PACKAGE_NAME clickgo-console)
set(CPACK_DEBIAN_CONSOLE_PACKAGE_SECTION misc)
set(CPACK_COMPONENT_CONSOLE_DESCRIPTION "ClickGo operator console (Qt)
The operator side of ClickGo: shows a robot's video, map and state, sends it
to the floor point clicked on the video, and drives it with a joystick,
keyboard or gamepad. Finds robots on the DDS domain; in the desktop's menu
as ClickGo Console.")
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME clickgo-tools)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_TOOLS_PACKAGE_RECOMMENDS clickgo-agent)
set(CPACK_COMPONENT_TOOLS_DESCRIPTION "ClickGo command-line tools
clickgo-project maps pixels to floor points and back for a robot file,
clickgo-calibrate calibrates a camera from checkerboard pictures, and
clickgo-bench runs the navigation trials on the simulator. clickgo-bench
reads the presets that clickgo-agent installs in /usr/share/clickgo.")

# Maintainer scripts and conffiles of the agent.
set(_ctl ${CMAKE_BINARY_DIR}/debian/clickgo-agent-control)
file(MAKE_DIRECTORY ${_ctl})
set(_conffiles_text "")
foreach(f IN LISTS _conffiles)
  string(APPEND _conffiles_text "${CLICKGO_INSTALL_CONFDIR}/${f}\n")
endforeach()
file(WRITE ${_ctl}/conffiles "${_conffiles_text}")
foreach(script postinst prerm postrm)
  configure_file(${_deb}/agent.${script} ${_ctl}/${script} COPYONLY)
endforeach()
set(CPACK_DEBIAN_AGENT_PACKAGE_CONTROL_EXTRA
  ${_ctl}/conffiles ${_ctl}/postinst ${_ctl}/prerm ${_ctl}/postrm)

include(CPack)
