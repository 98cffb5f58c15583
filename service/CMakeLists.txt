# The shell library: configuration loading (yaml-cpp stays inside it) and the plugin host.
add_library(fdi_shell src/config.cpp src/plugin_host.cpp)
add_library(fdi::shell ALIAS fdi_shell)
target_include_directories(fdi_shell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_shell PUBLIC fdi::core PRIVATE yaml-cpp fdi_plugin_sdk ${CMAKE_DL_LIBS})
target_compile_definitions(fdi_shell PRIVATE
  FDI_BUILD_PLUGIN_DIR="${FDI_PLUGIN_OUTPUT_DIR}"
  FDI_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/lib/fdi/plugins")
fdi_set_warnings(fdi_shell)
