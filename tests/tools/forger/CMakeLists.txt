# fdi-forger (a test tool, never installed): forges samples, health and commands as any
# participant of the domain could (tests/security/attacks.cmake, tests/latejoin/latejoin.cmake).
add_executable(fdi-forger forger.cpp)
target_link_libraries(fdi-forger PRIVATE fdi_dds_wire fdi::config Threads::Threads)
fdi_set_warnings(fdi-forger)
add_dependencies(fdi_dds_tools fdi-forger)
