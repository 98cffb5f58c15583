# Monte Carlo runner (threads live here, not in the core) and the fdi-montecarlo CLI.
file(GLOB FDI_THESIS_CSV ${PROJECT_SOURCE_DIR}/tests/data/thesis/*.csv)
list(SORT FDI_THESIS_CSV)
fdi_embed_files(${CMAKE_CURRENT_BINARY_DIR}/thesis_tables_embedded.cpp NAMESPACE fdi::mc::embedded FILES ${FDI_THESIS_CSV})

# The experiment schema (experiment_config.hpp), through the generic reader.
add_library(fdi_experiment_config experiment_config.cpp)
target_include_directories(fdi_experiment_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_experiment_config PUBLIC fdi::config fdi::sim_config fdi::simulation fdi::recording)
fdi_set_warnings(fdi_experiment_config)

add_library(fdi_montecarlo runner.cpp csv.cpp tables.cpp compare.cpp gnuplot.cpp real_runner.cpp real_tables.cpp ${CMAKE_CURRENT_BINARY_DIR}/thesis_tables_embedded.cpp)
target_include_directories(fdi_montecarlo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_montecarlo PUBLIC fdi::simulation fdi_experiment_config fdi::plugin_host fdi_app Threads::Threads)  # fdi_app: commands.hpp's UsageError
fdi_set_warnings(fdi_montecarlo)

# `validate`: every schema and the plugin host (kept out of fdi::config).
add_library(fdi_config_validate validate_config.cpp)
target_link_libraries(fdi_config_validate PUBLIC fdi_experiment_config fdi_scenario_config fdi::service_config
  PRIVATE fdi::plugin_host)
fdi_set_warnings(fdi_config_validate)

# `attitude`: what a rate fault costs the attitude on real flights (attitude_config.hpp: the
# `attitude_study:` schema, validated like every config; attitude_study.hpp: the study; its files
# by job: the runs, the tables, the figures, the command).
add_library(fdi_attitude_config attitude_config.cpp)
target_link_libraries(fdi_attitude_config PUBLIC fdi_experiment_config fdi::recording)
fdi_set_warnings(fdi_attitude_config)
target_link_libraries(fdi_config_validate PUBLIC fdi_attitude_config)
add_library(fdi_attitude_study attitude_study.cpp attitude_report.cpp attitude_plots.cpp attitude_commands.cpp)
target_link_libraries(fdi_attitude_study PUBLIC fdi_attitude_config fdi_montecarlo fdi::recording)
fdi_set_warnings(fdi_attitude_study)

add_executable(fdi-montecarlo main.cpp commands.cpp)
target_link_libraries(fdi-montecarlo PRIVATE fdi_montecarlo fdi_config_validate fdi::cli fdi::paths)
fdi_set_warnings(fdi-montecarlo)
target_link_libraries(fdi-montecarlo PRIVATE fdi_attitude_study)
install(TARGETS fdi-montecarlo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fdi/configs)
# the strategies it loads at run time are built with it
add_dependencies(fdi-montecarlo fdi_strategy_aux_sensor fdi_strategy_knn_cluster fdi_strategy_five_principal fdi_strategy_parity_glr)
add_dependencies(fdi-montecarlo fdi_strategy_imu_array)  # the attitude study's group
