# An isolation strategy built outside the FDI source tree, against an installed fdi only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<fdi install prefix>
#   cmake --build build && cmake --install build --prefix <fdi install prefix>
# The installed fdi-service then loads it by name (isolation: {plugin: parity_vote}); installed
# elsewhere, add its directory to FDI_PLUGIN_PATH.
cmake_minimum_required(VERSION 3.16)
project(fdi_example_parity_vote VERSION 1.0 LANGUAGES CXX)

find_package(fdi 0.1 REQUIRED)

fdi_add_strategy_plugin(parity_vote SOURCES parity_vote.cpp)
# the toolkit: ParitySpace (whitened parity space, GLR), Confirmations (the kappa count)
target_link_libraries(fdi_strategy_parity_vote PRIVATE fdi::runtime)
target_compile_options(fdi_strategy_parity_vote PRIVATE -Wall -Wextra -Werror)
