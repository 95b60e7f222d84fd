# The Debian packages (label `package`): cpack in this build tree, the packages unpacked with
# dpkg-deb -x, the installed programs run from there with nothing read from the source tree,
# no source or build path in any installed file, lintian, systemd-analyze verify.

# The library function behind clickgo-agent --check (no packages needed).
add_executable(test_config_check test_config_check.cpp)
target_link_libraries(test_config_check PRIVATE clickgo::agent_service clickgo_test_process
  GTest::gtest_main clickgo_warnings)
gtest_discover_tests(test_config_check DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "agent")

find_program(CLICKGO_DPKG_DEB dpkg-deb)
if(NOT CLICKGO_DPKG_DEB OR NOT TARGET clickgo-agent OR NOT TARGET clickgo-console)
  message(STATUS "dpkg-deb or a packaged program missing: package tests disabled")
  return()
endif()
set(_out ${CMAKE_CURRENT_BINARY_DIR}/packages)
set(_here ${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME package_build COMMAND ${_here}/build_packages.sh ${CMAKE_BINARY_DIR} ${_out})
set_tests_properties(package_build PROPERTIES FIXTURES_SETUP clickgo_packages TIMEOUT 900
  LABELS package RUN_SERIAL TRUE)

add_test(NAME package_no_build_paths
  COMMAND ${_here}/check_paths.sh ${_out}/root ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
add_test(NAME package_lintian COMMAND ${_here}/lintian.sh ${_out} ${_here}/lintian-allowed.txt)
add_test(NAME package_systemd_verify COMMAND ${_here}/systemd_verify.sh ${_out}/root)
set_tests_properties(package_no_build_paths package_lintian package_systemd_verify PROPERTIES
  FIXTURES_REQUIRED clickgo_packages LABELS package SKIP_RETURN_CODE 77 TIMEOUT 300)

find_program(CLICKGO_STRACE strace)
if(NOT CLICKGO_STRACE)
  set(CLICKGO_STRACE "")
endif()
add_executable(test_package_installed test_installed.cpp)
target_link_libraries(test_package_installed PRIVATE clickgo::agent_client clickgo_test_process
  nlohmann_json::nlohmann_json GTest::gtest_main Threads::Threads clickgo_warnings)
target_compile_definitions(test_package_installed PRIVATE
  CLICKGO_PACKAGE_DIR="${_out}"
  CLICKGO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CLICKGO_BINARY_DIR="${CMAKE_BINARY_DIR}"
  CLICKGO_VERSION="${PROJECT_VERSION}"
  CLICKGO_STRACE_BIN="${CLICKGO_STRACE}")
add_test(NAME package_installed COMMAND test_package_installed)
set_tests_properties(package_installed PROPERTIES FIXTURES_REQUIRED clickgo_packages
  LABELS package RUN_SERIAL TRUE TIMEOUT 300 ENVIRONMENT "SKIP_DEFAULT_XML=1")

# The console end-to-end click-to-go (tests/e2e) against the installed programs: the same
# test program, built with the unpacked root's bin/ and share/clickgo/ instead of the build
# tree's, under Xvfb.
find_program(CLICKGO_PKG_XVFB_RUN xvfb-run)
if(CLICKGO_PKG_XVFB_RUN AND EXISTS ${CMAKE_SOURCE_DIR}/tests/e2e/test_console_e2e.cpp)
  set(_e2e ${CMAKE_SOURCE_DIR}/tests/e2e)
  add_executable(test_package_console_e2e ${_e2e}/test_console_e2e.cpp ${_e2e}/e2e_util.cpp)
  target_include_directories(test_package_console_e2e PRIVATE ${_e2e})
  target_link_libraries(test_package_console_e2e PRIVATE clickgo::core GTest::gtest yaml-cpp
    nlohmann_json::nlohmann_json ${OpenCV_LIBS} Threads::Threads clickgo_warnings)
  target_compile_definitions(test_package_console_e2e PRIVATE
    CLICKGO_E2E_BIN_DIR="${_out}/root/usr/bin"
    CLICKGO_E2E_RESOURCE_DIR="${_out}/root/usr/share/clickgo"
    CLICKGO_E2E_ARTEFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}/artefacts")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/artefacts)
  add_test(NAME package_console_e2e
    COMMAND ${CLICKGO_PKG_XVFB_RUN} -a -s "-screen 0 1400x900x24"
            $<TARGET_FILE:test_package_console_e2e>)
  set_tests_properties(package_console_e2e PROPERTIES FIXTURES_REQUIRED clickgo_packages
    SKIP_RETURN_CODE 77 TIMEOUT 400 LABELS "package;e2e" RUN_SERIAL TRUE
    ENVIRONMENT "CLICKGO_RESOURCES=")
endif()
