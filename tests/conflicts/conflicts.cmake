# Conflicting sources without security: the core's rule and the engine's log lines (no DDS),
# then two simulators publishing one group at once over DDS (domain 225) against one alone
# (domain 226).
add_executable(fdi-conflict-tests ${CMAKE_CURRENT_LIST_DIR}/test_conflicts.cpp)
target_link_libraries(fdi-conflict-tests PRIVATE fdi_test_main fdi_service_engine fdi::simulation fdi::config Catch2::Catch2)
target_compile_definitions(fdi-conflict-tests PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fdi_set_warnings(fdi-conflict-tests)
catch_discover_tests(fdi-conflict-tests TEST_PREFIX "conflicts." PROPERTIES TIMEOUT 120)

fdi_add_dds_test(NAME dds.conflicting_sources_flagged SCRIPT conflicts/two_writers.sh DOMAIN 225 226 ARGS 226)
