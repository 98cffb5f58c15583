# fdi-latejoin-probe (a test tool, never installed): joins late N times and times the first
# health (tests/latejoin/latejoin.cmake).
add_executable(fdi-latejoin-probe latejoin_probe.cpp)
target_link_libraries(fdi-latejoin-probe PRIVATE fdi_dds_wire fdi::config Threads::Threads)
fdi_set_warnings(fdi-latejoin-probe)
add_dependencies(fdi_dds_tools fdi-latejoin-probe)
