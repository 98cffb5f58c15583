# A sharded fleet (included by tests/CMakeLists.txt). Domain 110.
#  - fleet.group_filter_unit: the filter expression, its parsing and the payload's group_id
#    (no DDS);
#  - dds.fleet_two_shards_no_unknown_group: two services with disjoint halves of a 20-vehicle
#    fleet; unknown_group 0 with the content filter, > 0 with group_filter: false.
add_executable(fdi-fleet-tests ${CMAKE_CURRENT_SOURCE_DIR}/fleet/test_group_filter.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/sanitizer_fastdds.cpp)  # Fast DDS's own new-delete-type-mismatch under ASan
target_link_libraries(fdi-fleet-tests PRIVATE fdi_test_main fdi_dds_wire Catch2::Catch2)
fdi_set_warnings(fdi-fleet-tests)
catch_discover_tests(fdi-fleet-tests TEST_PREFIX "fleet." PROPERTIES TIMEOUT 60)

fdi_add_dds_test(NAME dds.fleet_two_shards_no_unknown_group SCRIPT fleet/fleet_sharded.sh DOMAIN 110
  ARGS ${PROJECT_SOURCE_DIR} SERIAL)
