# Issue 16, deliverable 3: real hosts from Linux network namespaces (tests/multihost/netns.sh).
# Included from tests/CMakeLists.txt. Root only (ip netns): otherwise each test exits 77, SKIPPED.
# DDS domains 140-144 (inside the test's own namespaces).
set(FDI_MH ${CMAKE_CURRENT_LIST_DIR})
add_test(NAME dds.multihost_multicast_discovery
  COMMAND bash ${FDI_MH}/multicast_discovery.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 140)
add_test(NAME dds.multihost_link_cut_stale_and_back
  COMMAND bash ${FDI_MH}/link_cut.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 142)
add_test(NAME dds.multihost_discovery_server_without_multicast
  COMMAND bash ${FDI_MH}/discovery_server.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 141)
set(fdi_multihost_tests dds.multihost_multicast_discovery dds.multihost_discovery_server_without_multicast
  dds.multihost_link_cut_stale_and_back)
# The hot standby across hosts needs the service's hot standby (service/dds/standby.cpp,
# service.ownership_strength): registered once that is in the tree.
if(EXISTS ${PROJECT_SOURCE_DIR}/service/dds/standby.cpp)
  add_test(NAME dds.multihost_standby_serves_through_primary_cut
    COMMAND bash ${FDI_MH}/standby_cut.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 143)
  list(APPEND fdi_multihost_tests dds.multihost_standby_serves_through_primary_cut)
endif()
set_tests_properties(${fdi_multihost_tests} PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 240 SKIP_RETURN_CODE 77)
