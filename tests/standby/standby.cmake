# Issue 16, hot standby (included by tests/CMakeLists.txt): two instances, exclusive ownership,
# the primary SIGKILLed or SIGSTOPped and coming back. Domains 117-118.
add_test(NAME dds.standby_takes_over_primary_killed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/standby/standby.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 117 kill)
add_test(NAME dds.standby_takes_over_primary_stopped
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/standby/standby.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 118 stop)
set_tests_properties(dds.standby_takes_over_primary_killed dds.standby_takes_over_primary_stopped PROPERTIES
  RESOURCE_LOCK fdi_dds TIMEOUT 240)
