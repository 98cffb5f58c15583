add_executable(fdi-bench bench_core.cpp)
target_link_libraries(fdi-bench PRIVATE fdi::simulation fdi::config fdi::plugin_host fdi_montecarlo fdi::cli fdi::paths fdi::recording)
add_dependencies(fdi-bench fdi_strategy_aux_sensor fdi_strategy_knn_cluster fdi_strategy_five_principal fdi_strategy_parity_glr fdi_strategy_imu_array)
fdi_set_warnings(fdi-bench)

add_executable(fdi-bench-dds bench_dds.cpp)
target_link_libraries(fdi-bench-dds PRIVATE fdi_dds_wire fdi::cli fdi::simulation Threads::Threads)
fdi_set_warnings(fdi-bench-dds)
