# Google Benchmark targets (figures, not pass/fail tests).
clickgo_add_subdirectory_if_present(projection)
clickgo_add_subdirectory_if_present(nav)
clickgo_add_subdirectory_if_present(sim)
clickgo_add_subdirectory_if_present(transport)
clickgo_add_subdirectory_if_present(link)
