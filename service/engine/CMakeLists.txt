# The service's DDS-free part (include prefix fdi/service/): no DDS, no clock reads, no threads.
#   fdi_service_config   the service's config schema (service_config.hpp), through fdi::config;
#   fdi_service_engine   the engine (engine.hpp: events in, health/recovered/calibration out, one
#                        GroupMonitor per group, the operator commands' rules) and the state
#                        store (state_store.hpp: persisted isolations, files only).
find_package(spdlog REQUIRED)
add_library(fdi_service_config src/service_config.cpp)
add_library(fdi::service_config ALIAS fdi_service_config)
target_include_directories(fdi_service_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_service_config PUBLIC fdi::config fdi::runtime)
fdi_set_warnings(fdi_service_config)

add_library(fdi_service_engine src/engine.cpp src/engine_commands.cpp src/narration.cpp src/state_store.cpp
  src/isolation_keeper.cpp)
target_include_directories(fdi_service_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_service_engine PUBLIC fdi::runtime fdi::service_config fdi::plugin_host PRIVATE spdlog::spdlog)
fdi_set_warnings(fdi_service_engine)
