add_executable(fdi-bench bench_core.cpp)
target_link_libraries(fdi-bench PRIVATE fdi::core fdi_montecarlo)
fdi_set_warnings(fdi-bench)
