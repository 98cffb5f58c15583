# fdi-ctl: the operator's command line. It needs only the wire: the IDL types, the
# QoS and the participant, like fdi-monitor.
find_package(nlohmann_json 3 REQUIRED)
add_executable(fdi-ctl main.cpp ctl_app.cpp)
target_link_libraries(fdi-ctl PRIVATE fdi_dds_wire fdi::cli nlohmann_json::nlohmann_json Threads::Threads)
fdi_set_warnings(fdi-ctl)
install(TARGETS fdi-ctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
