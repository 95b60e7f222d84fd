# Agent libraries, one folder each; the service and the tools link them.
clickgo_add_subdirectory_if_present(driver)
clickgo_add_subdirectory_if_present(sim)
clickgo_add_subdirectory_if_present(nav)
clickgo_add_subdirectory_if_present(safety)
clickgo_add_subdirectory_if_present(hw)
clickgo_add_subdirectory_if_present(service)
clickgo_add_subdirectory_if_present(bench)
