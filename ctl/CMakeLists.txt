# fdi-ctl: the operator's command line (issue 15). It needs only the wire: the IDL types, the
# QoS and the participant, like fdi-monitor.
add_executable(fdi-ctl main.cpp)
target_link_libraries(fdi-ctl PRIVATE fdi_dds_wire fdi::cli Threads::Threads)
fdi_set_warnings(fdi-ctl)
install(TARGETS fdi-ctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
