# Issue 16, part 5: chaos (tests/chaos/chaos.sh): seeded random SIGKILL + restart of the
# simulator, the primary and standby services and the monitor, and link flaps, on hosts from
# network namespaces (tests/multihost/netns.sh), invariants checked after every event.
# Included from tests/CMakeLists.txt. Root only (ip netns): otherwise exit 77, SKIPPED. Domain 145.
add_test(NAME dds.chaos_kill_restart_flap
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/chaos.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 145)
set_tests_properties(dds.chaos_kill_restart_flap PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 240 SKIP_RETURN_CODE 77)
