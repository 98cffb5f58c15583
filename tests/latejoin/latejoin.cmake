# Issue 16, deliverable 1 (included by tests/CMakeLists.txt): late joiners get the state within
# 200 ms of matching, every time, with Fast DDS and Cyclone DDS readers; and a sample writer that
# leaves cleanly is logged as gone at once. Domains 114-116.
# fdi-latejoin-probe: a test tool, never installed (joins late N times, times the first health).
add_executable(fdi-latejoin-probe ${CMAKE_CURRENT_SOURCE_DIR}/tools/latejoin_probe/latejoin_probe.cpp)
target_link_libraries(fdi-latejoin-probe PRIVATE fdi_dds_wire fdi::config Threads::Threads)
fdi_set_warnings(fdi-latejoin-probe)
add_dependencies(fdi_dds_tools fdi-latejoin-probe)

set(FDI_LJ ${CMAKE_CURRENT_SOURCE_DIR}/latejoin)
add_test(NAME dds.late_join_fastdds_20_within_200ms
  COMMAND bash ${FDI_LJ}/late_join_repeated.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 114 fastdds 20
          ${PROJECT_SOURCE_DIR})
# Cyclone DDS 0.10 (C, types by idlc from idl/fdi.idl alone, built at test time with cc): 15 joins.
# Its reader's ownership is the contract's health reader's (SHARED and EXCLUSIVE never match),
# asked of fdi-latejoin-probe --print-ownership.
add_test(NAME dds.late_join_cyclone_15_within_200ms
  COMMAND bash ${FDI_LJ}/late_join_repeated.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 115 cyclone 15
          ${PROJECT_SOURCE_DIR} contract)
set(fdi_latejoin_tests dds.late_join_fastdds_20_within_200ms dds.late_join_cyclone_15_within_200ms)
set_tests_properties(${fdi_latejoin_tests} PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 240)
# A sample writer that leaves cleanly (Fast DDS and Cyclone DDS) is logged as gone within 1 s.
add_test(NAME dds.writer_leaving_cleanly_logged_at_once
  COMMAND bash ${FDI_LJ}/writer_leaves.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 116 ${PROJECT_SOURCE_DIR})
set_tests_properties(dds.writer_leaving_cleanly_logged_at_once PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 240)
add_dependencies(fdi_dds_tools fdi-forger)
