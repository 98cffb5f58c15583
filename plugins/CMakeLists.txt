# Isolation strategies, one shared library each, loaded at run time through the plugin SDK.
set(FDI_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/${FDI_PLUGIN_INSTALL_DIR} CACHE INTERNAL "where plugins are built (the install layout)")

# The SDK: the C ABI header and the C++ settings helper (installed; see cmake/fdi-config.cmake.in).
add_library(fdi_plugin_sdk INTERFACE)
add_library(fdi::plugin_sdk ALIAS fdi_plugin_sdk)
set_target_properties(fdi_plugin_sdk PROPERTIES EXPORT_NAME plugin_sdk)
target_include_directories(fdi_plugin_sdk INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sdk/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(FILES sdk/include/fdi/plugin_sdk.h sdk/include/fdi/plugin_params.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fdi)

add_subdirectory(host)

include(FdiStrategyPlugin)
# This project's plugins: the same helper as third parties', plus the toolkit and our warnings.
function(fdi_add_plugin name)
  fdi_add_strategy_plugin(${name} OUTPUT_DIRECTORY ${FDI_PLUGIN_OUTPUT_DIR} ${ARGN})
  target_include_directories(fdi_strategy_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_link_libraries(fdi_strategy_${name} PRIVATE fdi::runtime)
  fdi_set_warnings(fdi_strategy_${name})
endfunction()

fdi_add_plugin(aux_sensor SOURCES aux_sensor/aux_sensor.cpp)
fdi_add_plugin(knn_cluster SOURCES knn_cluster/knn_cluster.cpp)
fdi_add_plugin(five_principal SOURCES five_principal/five_principal.cpp)
fdi_add_plugin(parity_glr SOURCES parity_glr/parity_glr.cpp)
fdi_add_plugin(imu_array SOURCES imu_array/imu_array.cpp)

if(FDI_BUILD_TESTS)
  fdi_add_plugin(fixture_ok SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_NAME="fixture_ok" NO_INSTALL)
  fdi_add_plugin(fixture_bad_abi SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_BAD_ABI NO_INSTALL)
  fdi_add_plugin(fixture_short_descriptor SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_SHORT_DESCRIPTOR NO_INSTALL)
  fdi_add_plugin(fixture_no_entry SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_NO_ENTRY NO_INSTALL)
  fdi_add_plugin(fixture_init_fails SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_INIT_FAILS FIXTURE_NAME="fixture_init_fails" NO_INSTALL)
  fdi_add_plugin(fixture_evaluate_throws SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_EVALUATE_THROWS FIXTURE_NAME="fixture_evaluate_throws" NO_INSTALL)
  fdi_add_plugin(fixture_bad_mask SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_BAD_MASK FIXTURE_NAME="fixture_bad_mask" NO_INSTALL)
  fdi_add_plugin(fixture_wrong_name SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_NAME="something_else" NO_INSTALL)
  # built against the frozen ABI 4.0 header: a plugin of an older minor must keep loading
  fdi_add_plugin(fixture_abi_4_0 SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_NAME="fixture_abi_4_0" NO_INSTALL)
  target_include_directories(fdi_strategy_fixture_abi_4_0 BEFORE PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/abi_4_0)
endif()
