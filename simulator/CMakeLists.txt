add_subdirectory(montecarlo)

add_executable(fdi-geometry geometry/main.cpp)
target_link_libraries(fdi-geometry PRIVATE fdi::core fdi::shell)
fdi_set_warnings(fdi-geometry)
install(TARGETS fdi-geometry RUNTIME DESTINATION bin)
