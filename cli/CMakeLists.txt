# What every executable shares at its edge:
#   fdi::cli    CLI11 plus the project's command-line conventions (fdi/cli.hpp: --help, --version,
#               usage errors) and the app pattern (fdi/app.hpp: run_main's exit statuses,
#               StopSignal), the latter two compiled in fdi_app;
#   fdi::paths  where plugins and configs are found, relative to the executable (fdi/paths.hpp).
find_package(CLI11 2 REQUIRED)
add_library(fdi_cli INTERFACE)
add_library(fdi::cli ALIAS fdi_cli)
target_include_directories(fdi_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_cli INTERFACE CLI11::CLI11 fdi_app)

# The version --version prints: PROJECT_VERSION, and the git revision written at each build into
# one tiny generated file (rewritten only when it changes: HEAD moving relinks, it recompiles
# nothing else).
add_custom_target(fdi_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/git_revision.cpp.in
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/git_revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp
  COMMENT "git revision for --version" VERBATIM)
add_library(fdi_app STATIC src/app.cpp ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp)
add_dependencies(fdi_app fdi_git_revision)
target_include_directories(fdi_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(fdi_app PRIVATE FDI_VERSION="${PROJECT_VERSION}")
fdi_set_warnings(fdi_app)

# The build tree mirrors the install layout (bin/, lib/fdi/plugins, share/fdi/configs), so the
# same relative lookups serve both; only FDI_DEV_PATHS adds absolute build/source directories.
option(FDI_DEV_PATHS "Also search the build tree's plugins and the source tree's configs (developers only; never for a package)" OFF)
file(RELATIVE_PATH FDI_REL_BIN_TO_PLUGINS ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${FDI_PLUGIN_INSTALL_DIR})
file(RELATIVE_PATH FDI_REL_BIN_TO_CONFIGS ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/fdi/configs)
if(CMAKE_INSTALL_FULL_SYSCONFDIR STREQUAL "/etc")
  set(FDI_SYSCONF_DIR /etc)   # a /usr install (the .deb): the system's /etc, not one beside bin/
else()
  file(RELATIVE_PATH FDI_SYSCONF_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_SYSCONFDIR})
endif()
add_library(fdi_paths STATIC src/paths.cpp)
add_library(fdi::paths ALIAS fdi_paths)
target_include_directories(fdi_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(fdi_paths PRIVATE FDI_REL_BIN_TO_PLUGINS="${FDI_REL_BIN_TO_PLUGINS}"
  FDI_REL_BIN_TO_CONFIGS="${FDI_REL_BIN_TO_CONFIGS}" FDI_SYSCONF_DIR="${FDI_SYSCONF_DIR}")
if(FDI_DEV_PATHS)
  target_compile_definitions(fdi_paths PRIVATE FDI_DEV_PLUGIN_DIR="${PROJECT_BINARY_DIR}/${FDI_PLUGIN_INSTALL_DIR}"
    FDI_DEV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
endif()
fdi_set_warnings(fdi_paths)
