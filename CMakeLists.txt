cmake_minimum_required(VERSION 3.25)
project(fdi_redundant_inertial VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FDI_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (on in CI)" OFF)
option(FDI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FDI_BUILD_TESTS "Build the Catch2 test suite" ON)
# The Foxglove WebSocket server (monitor/foxglove_server.hpp) and its test: not wired into
# fdi-monitor yet (docs/dashboard.md), so off by default: its Boost.Beast translation unit costs
# a minute and a half of every cold build, which the test budget has not got.
option(FDI_FOXGLOVE "Build the Foxglove WebSocket server library and its test" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FdiWarnings)
include(FdiSanitizers)
include(FdiFuzz)  # FDI_FUZZ: libFuzzer targets (tests/fuzz/), clang only
include(FdiEmbed)
include(GNUInstallDirs)
set(FDI_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/fdi/plugins)  # one place: plugins, the SDK package, the lookups
# The build tree has the install tree's layout (bin/, lib/fdi/plugins/, share/fdi/configs ->
# the source configs), so the executables find plugins and configs the same way in both,
# relative to themselves, with no build or source path compiled in (cli/: fdi::paths).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/fdi)
if(NOT EXISTS ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/fdi/configs)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/configs ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/fdi/configs SYMBOLIC)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)   # header-only Boost.Math: Beta quantile for Clopper-Pearson
find_package(Threads REQUIRED)

add_subdirectory(cli)
add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(idl)
add_subdirectory(ros2)
add_subdirectory(dds)
add_subdirectory(plugins)
add_subdirectory(service)
add_subdirectory(mcap)
add_subdirectory(simulator)
add_subdirectory(monitor)
add_subdirectory(ctl)
add_subdirectory(bench)
include(FdiInstall)
add_subdirectory(packaging)

if(FDI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
