# The plugin host (fdi/plugin_host.hpp): finds, loads and checks isolation-strategy plugins
# through the SDK's C ABI; the only user of libdl. The service, the Monte Carlo and the bench
# load their strategies through it.
add_library(fdi_plugin_host src/plugin_host.cpp)
add_library(fdi::plugin_host ALIAS fdi_plugin_host)
target_include_directories(fdi_plugin_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_plugin_host PUBLIC fdi::runtime PRIVATE fdi_plugin_sdk fdi::paths ${CMAKE_DL_LIBS})
fdi_set_warnings(fdi_plugin_host)
