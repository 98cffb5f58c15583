# The shell library: configuration loading (yaml-cpp stays inside it) and the plugin host.
add_library(fdi_shell src/config.cpp src/plugin_host.cpp)
add_library(fdi::shell ALIAS fdi_shell)
target_include_directories(fdi_shell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_shell PUBLIC fdi::simulation PRIVATE yaml-cpp fdi_plugin_sdk ${CMAKE_DL_LIBS})
target_compile_definitions(fdi_shell PRIVATE
  FDI_BUILD_PLUGIN_DIR="${FDI_PLUGIN_OUTPUT_DIR}"
  FDI_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/lib/fdi/plugins")
fdi_set_warnings(fdi_shell)

# The DDS side: shared wire helpers and the service executable.
add_library(fdi_dds dds/dds_common.cpp)
target_include_directories(fdi_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dds)
target_link_libraries(fdi_dds PUBLIC fdi::idl fdi::simulation fdi::shell)
target_compile_definitions(fdi_dds PUBLIC
  FDI_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs"
  FDI_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_PREFIX}/share/fdi/configs")
fdi_set_warnings(fdi_dds)

find_package(spdlog REQUIRED)
add_executable(fdi-service dds/service_main.cpp)
target_link_libraries(fdi-service PRIVATE fdi_dds spdlog::spdlog Threads::Threads)
fdi_set_warnings(fdi-service)
# the service loads these at run time
add_dependencies(fdi-service fdi_strategy_aux_sensor fdi_strategy_knn_cluster fdi_strategy_five_principal fdi_strategy_parity_glr)
install(TARGETS fdi-service RUNTIME DESTINATION bin)
