# The plugin host (fdi/plugin_host.hpp): loads isolation-strategy plugins; the only user of libdl.
add_library(fdi_plugin_host src/plugin_host.cpp)
add_library(fdi::plugin_host ALIAS fdi_plugin_host)
target_include_directories(fdi_plugin_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_plugin_host PUBLIC fdi::runtime PRIVATE fdi_plugin_sdk fdi::paths ${CMAKE_DL_LIBS})
fdi_set_warnings(fdi_plugin_host)

# The service's config schema (fdi/service_config.hpp), through the generic reader fdi::config.
add_library(fdi_service_config src/service_config.cpp)
add_library(fdi::service_config ALIAS fdi_service_config)
target_include_directories(fdi_service_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_service_config PUBLIC fdi::config fdi::runtime)
fdi_set_warnings(fdi_service_config)


# The DDS side. fdi_dds_wire: what every DDS tool shares (topics, QoS, the participant and its
# entities, the IDL's names): only the IDL types and Fast DDS, so fdi-monitor links no FDI
# pipeline. fdi_dds: the core <-> IDL conversions, for the service and the simulator.
# fdi_service_engine: the service's engine, no DDS. fdi_service_dds: its ingest and publisher.
# security_check.cpp: the start-up check of the DDS Security files (OpenSSL's libcrypto).
find_package(OpenSSL REQUIRED)
add_library(fdi_dds_wire dds/wire.cpp dds/domain.cpp dds/group_filter.cpp dds/security_check.cpp)
target_include_directories(fdi_dds_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dds)
target_link_libraries(fdi_dds_wire PUBLIC fdi::idl fdi::cli fdi::config PRIVATE OpenSSL::Crypto)
fdi_set_warnings(fdi_dds_wire)

add_library(fdi_dds dds/convert.cpp)
target_link_libraries(fdi_dds PUBLIC fdi_dds_wire fdi::config fdi::runtime fdi::paths)
fdi_set_warnings(fdi_dds)

find_package(spdlog REQUIRED)
add_library(fdi_service_engine dds/engine.cpp dds/state_store.cpp)  # state_store: persisted isolations (files, no DDS)
target_include_directories(fdi_service_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dds)
target_link_libraries(fdi_service_engine PUBLIC fdi::runtime fdi::service_config fdi::plugin_host PRIVATE spdlog::spdlog)
fdi_set_warnings(fdi_service_engine)

find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(fdi_service_dds dds/ingest.cpp dds/publisher.cpp dds/systemd_notify.cpp dds/service_app.cpp dds/commands.cpp
  dds/standby.cpp dds/stall_clock.cpp)
target_link_libraries(fdi_service_dds PUBLIC fdi_dds fdi_service_engine spdlog::spdlog Threads::Threads
  PRIVATE PkgConfig::LIBSYSTEMD)
# The Prometheus endpoint (metrics.hpp: no prometheus type in any header; docs/service.md, "Metrics").
find_package(prometheus-cpp REQUIRED)
target_sources(fdi_service_dds PRIVATE dds/metrics.cpp)
target_link_libraries(fdi_service_dds PRIVATE prometheus-cpp::pull prometheus-cpp::core)
fdi_set_warnings(fdi_service_dds)

add_executable(fdi-service dds/service_main.cpp)
target_link_libraries(fdi-service PRIVATE fdi_service_dds)
fdi_set_warnings(fdi-service)
# the service loads these at run time
add_dependencies(fdi-service fdi_strategy_aux_sensor fdi_strategy_knn_cluster fdi_strategy_five_principal fdi_strategy_parity_glr
  fdi_strategy_imu_array)
install(TARGETS fdi-service RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The systemd unit (Type=notify, watchdog), configured with the install paths.
configure_file(${PROJECT_SOURCE_DIR}/packaging/systemd/fdi-service.service.in
  ${CMAKE_CURRENT_BINARY_DIR}/fdi-service.service @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fdi-service.service DESTINATION lib/systemd/system)
