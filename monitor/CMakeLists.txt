# fdi-monitor needs only the wire (IDL types, QoS, participant): no FDI pipeline.
find_package(nlohmann_json 3 REQUIRED)
add_executable(fdi-monitor main.cpp monitor_app.cpp json_output.cpp)
target_link_libraries(fdi-monitor PRIVATE fdi_dds_wire fdi::cli nlohmann_json::nlohmann_json Threads::Threads)
fdi_set_warnings(fdi-monitor)
install(TARGETS fdi-monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
