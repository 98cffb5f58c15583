# The service's DDS shell: ingest (listeners -> bounded queue), publisher, operator commands,
# hot standby, the stall clock, systemd notify, the Prometheus endpoint, the app and its main.
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_package(prometheus-cpp REQUIRED)
add_library(fdi_service_dds ingest.cpp publisher.cpp systemd_notify.cpp service_app.cpp commands.cpp
  standby.cpp metrics.cpp)  # metrics.hpp: no prometheus type in any header
target_include_directories(fdi_service_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_service_dds PUBLIC fdi_dds fdi_service_engine spdlog::spdlog Threads::Threads
  PRIVATE PkgConfig::LIBSYSTEMD prometheus-cpp::pull prometheus-cpp::core)
fdi_set_warnings(fdi_service_dds)

add_executable(fdi-service main.cpp)
target_link_libraries(fdi-service PRIVATE fdi_service_dds)
fdi_set_warnings(fdi-service)
# the service loads these at run time
add_dependencies(fdi-service fdi_strategy_aux_sensor fdi_strategy_knn_cluster fdi_strategy_five_principal fdi_strategy_parity_glr
  fdi_strategy_imu_array)
install(TARGETS fdi-service RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The systemd unit (Type=notify, watchdog), configured with the install paths.
configure_file(${PROJECT_SOURCE_DIR}/packaging/systemd/fdi-service.service.in
  ${PROJECT_BINARY_DIR}/service/fdi-service.service @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/service/fdi-service.service DESTINATION lib/systemd/system)
