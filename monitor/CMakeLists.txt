add_executable(fdi-monitor main.cpp)
target_link_libraries(fdi-monitor PRIVATE fdi_dds Threads::Threads)
fdi_set_warnings(fdi-monitor)
install(TARGETS fdi-monitor RUNTIME DESTINATION bin)
