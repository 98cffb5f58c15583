add_subdirectory(montecarlo)

add_executable(fdi-geometry geometry/main.cpp)
target_link_libraries(fdi-geometry PRIVATE fdi::simulation fdi::shell)
fdi_set_warnings(fdi-geometry)
install(TARGETS fdi-geometry RUNTIME DESTINATION bin)

find_package(spdlog REQUIRED)
add_executable(fdi-sim sim/main.cpp)
target_link_libraries(fdi-sim PRIVATE fdi_dds spdlog::spdlog Threads::Threads)
fdi_set_warnings(fdi-sim)
install(TARGETS fdi-sim RUNTIME DESTINATION bin)
