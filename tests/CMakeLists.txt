# Test tiers, one folder per area. Each registers its tests with gtest_discover_tests.
add_subdirectory(support)
clickgo_add_subdirectory_if_present(core)
clickgo_add_subdirectory_if_present(transport)
clickgo_add_subdirectory_if_present(sim)
clickgo_add_subdirectory_if_present(nav)
clickgo_add_subdirectory_if_present(safety)
clickgo_add_subdirectory_if_present(tracking)
clickgo_add_subdirectory_if_present(hw)
clickgo_add_subdirectory_if_present(agent)
if(CLICKGO_BUILD_CONSOLE)
  clickgo_add_subdirectory_if_present(console)
  clickgo_add_subdirectory_if_present(e2e)
endif()
clickgo_add_subdirectory_if_present(tools)
clickgo_add_subdirectory_if_present(video)
clickgo_add_subdirectory_if_present(ros2)
clickgo_add_subdirectory_if_present(net)
clickgo_add_subdirectory_if_present(package)

# The documentation stands alone: no file of the source tree cites the old out-of-repo
# specification by section; the contract is docs/CONTRACT.md. The second test runs the same
# check on a generated tree with one such citation, so the check is known to find one.
add_test(NAME Docs.NoCitationOfTheOldSpecification
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_spec_citations.cmake)
set(_spec_fixture ${CMAKE_CURRENT_BINARY_DIR}/spec_citation_fixture)
file(WRITE ${_spec_fixture}/src/cites.cpp "// the robot file (SP" "EC §1)\n")
add_test(NAME Docs.CitationCheckFindsACitation
         COMMAND ${CMAKE_COMMAND} -DROOT=${_spec_fixture}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_spec_citations.cmake)
set_tests_properties(Docs.NoCitationOfTheOldSpecification Docs.CitationCheckFindsACitation
                     PROPERTIES LABELS "docs" TIMEOUT 60)
set_tests_properties(Docs.CitationCheckFindsACitation
                     PROPERTIES PASS_REGULAR_EXPRESSION "src/cites.cpp: // the robot file")
clickgo_add_subdirectory_if_present(hardening)
if(CLICKGO_FUZZ)
  add_subdirectory(fuzz)
endif()
