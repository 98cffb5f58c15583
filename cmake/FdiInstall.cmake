# Installation of the SDK package (find_package(fdi)): headers, the exported targets, the
# config files. Executables, plugins, configs and the unit install themselves where they are
# defined; packaging/ turns the result into a .deb.
include(CMakePackageConfigHelpers)
set(FDI_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fdi)
file(STRINGS ${PROJECT_SOURCE_DIR}/plugins/sdk/include/fdi/plugin_sdk.h _abi REGEX "^#define FDI_PLUGIN_ABI_MAJOR ")
string(REGEX REPLACE ".*FDI_PLUGIN_ABI_MAJOR ([0-9]+)u.*" "\\1" FDI_PLUGIN_ABI_MAJOR "${_abi}")

set_target_properties(fdi_model PROPERTIES EXPORT_NAME model)
set_target_properties(fdi_runtime PROPERTIES EXPORT_NAME runtime)
install(TARGETS fdi_plugin_sdk fdi_model fdi_runtime EXPORT fdi-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/model/include/ ${PROJECT_SOURCE_DIR}/core/runtime/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fdi-targets NAMESPACE fdi:: DESTINATION ${FDI_CMAKE_INSTALL_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fdi-config.cmake.in
  ${PROJECT_BINARY_DIR}/fdi-config.cmake INSTALL_DESTINATION ${FDI_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fdi-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fdi-config.cmake ${PROJECT_BINARY_DIR}/fdi-config-version.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FdiStrategyPlugin.cmake DESTINATION ${FDI_CMAKE_INSTALL_DIR})
