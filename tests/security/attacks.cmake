# Issue 15's attacks (included by tests/CMakeLists.txt): fdi-forger, a test tool never
# installed, forges samples, health and commands as any participant of the domain could; the
# tests show each forgery bites without DDS Security and fails with it. Domains 205-214.
add_executable(fdi-forger ${CMAKE_CURRENT_SOURCE_DIR}/tools/forger/forger.cpp)
target_link_libraries(fdi-forger PRIVATE fdi_dds_wire fdi::config Threads::Threads)
fdi_set_warnings(fdi-forger)
