# The service's Prometheus endpoint (included by tests/CMakeLists.txt).
# Unit: the /metrics text over a plain HTTP GET on loopback, the `metrics:` key (no DDS).
# DDS: the real Prometheus server scrapes fdi-service and evaluates an alert rule. Domain 108.
add_executable(fdi-metrics-tests ${CMAKE_CURRENT_LIST_DIR}/test_metrics.cpp)
target_link_libraries(fdi-metrics-tests PRIVATE fdi_test_main fdi_service_dds fdi::simulation Catch2::Catch2)
target_compile_definitions(fdi-metrics-tests PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fdi_set_warnings(fdi-metrics-tests)
catch_discover_tests(fdi-metrics-tests TEST_PREFIX "metrics." PROPERTIES TIMEOUT 60)

fdi_add_dds_test(NAME dds.metrics_scraped_by_prometheus_alert_fires SCRIPT metrics/prometheus_scrape.sh DOMAIN 108)
