add_subdirectory(config)
add_subdirectory(recording)
add_subdirectory(montecarlo)

add_executable(fdi-geometry geometry/main.cpp)
target_link_libraries(fdi-geometry PRIVATE fdi::simulation fdi::config fdi::cli)
fdi_set_warnings(fdi-geometry)
install(TARGETS fdi-geometry RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The simulator's scenario schema (sim/scenario_config.hpp), through the generic reader.
add_library(fdi_scenario_config sim/scenario_config.cpp)
target_include_directories(fdi_scenario_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sim)
target_link_libraries(fdi_scenario_config PUBLIC fdi::config fdi::sim_config fdi::simulation fdi::recording)
fdi_set_warnings(fdi_scenario_config)

find_package(spdlog REQUIRED)
add_executable(fdi-sim sim/main.cpp sim/sim_app.cpp)
target_link_libraries(fdi-sim PRIVATE fdi_dds fdi_scenario_config fdi::recording fdi_mcap spdlog::spdlog Threads::Threads)
fdi_set_warnings(fdi-sim)
install(TARGETS fdi-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
