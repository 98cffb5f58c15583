# Isolation strategies, one shared library each, loaded at run time through plugins/sdk.
set(FDI_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/plugins CACHE INTERNAL "where plugins are built")

add_library(fdi_plugin_sdk INTERFACE)
target_include_directories(fdi_plugin_sdk INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/sdk/include)

# fdi_add_plugin(<strategy name> SOURCES ... [DEFINES ...] [NO_INSTALL])
function(fdi_add_plugin name)
  cmake_parse_arguments(P "NO_INSTALL" "" "SOURCES;DEFINES" ${ARGN})
  add_library(fdi_strategy_${name} MODULE ${P_SOURCES})
  set_target_properties(fdi_strategy_${name} PROPERTIES
    PREFIX "" OUTPUT_NAME fdi_strategy_${name}
    LIBRARY_OUTPUT_DIRECTORY ${FDI_PLUGIN_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(fdi_strategy_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_compile_definitions(fdi_strategy_${name} PRIVATE ${P_DEFINES})
  # the static core goes inside the plugin; its symbols stay private to it
  target_link_libraries(fdi_strategy_${name} PRIVATE fdi_plugin_sdk fdi::runtime -Wl,--exclude-libs,ALL -Wl,--no-undefined)
  fdi_set_warnings(fdi_strategy_${name})
  if(NOT P_NO_INSTALL)
    install(TARGETS fdi_strategy_${name} LIBRARY DESTINATION lib/fdi/plugins)
  endif()
endfunction()

fdi_add_plugin(aux_sensor SOURCES aux_sensor/aux_sensor.cpp)
fdi_add_plugin(knn_cluster SOURCES knn_cluster/knn_cluster.cpp)
fdi_add_plugin(five_principal SOURCES five_principal/five_principal.cpp)
fdi_add_plugin(parity_glr SOURCES parity_glr/parity_glr.cpp)

if(FDI_BUILD_TESTS)
  fdi_add_plugin(fixture_ok SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_NAME="fixture_ok" NO_INSTALL)
  fdi_add_plugin(fixture_bad_abi SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_BAD_ABI NO_INSTALL)
  fdi_add_plugin(fixture_no_entry SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_NO_ENTRY NO_INSTALL)
  fdi_add_plugin(fixture_init_fails SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_INIT_FAILS FIXTURE_NAME="fixture_init_fails" NO_INSTALL)
  fdi_add_plugin(fixture_evaluate_throws SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_EVALUATE_THROWS FIXTURE_NAME="fixture_evaluate_throws" NO_INSTALL)
  fdi_add_plugin(fixture_wrong_name SOURCES fixtures/fixtures.cpp DEFINES FIXTURE_NAME="something_else" NO_INSTALL)
endif()
