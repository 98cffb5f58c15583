# The simulator-only schemas (include prefix fdi/sim_config/): fault entries and trajectories,
# through the generic reader fdi::config, into fdi::simulation's types. Used by the scenario
# (fdi-sim) and experiment (fdi-montecarlo) schemas; the service never sees them.
add_library(fdi_sim_config src/fault_config.cpp src/trajectory_config.cpp)
add_library(fdi::sim_config ALIAS fdi_sim_config)
target_include_directories(fdi_sim_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_sim_config PUBLIC fdi::config fdi::simulation)
fdi_set_warnings(fdi_sim_config)
