# fdi::cli: CLI11 plus the project's command-line conventions (fdi/cli.hpp), for every executable.
find_package(CLI11 2 REQUIRED)
add_library(fdi_cli INTERFACE)
add_library(fdi::cli ALIAS fdi_cli)
target_include_directories(fdi_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_cli INTERFACE CLI11::CLI11)
