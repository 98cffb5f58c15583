# DDS Security at start-up (issue 15, docs/security.md): bad security files refused with one
# line and exit 2 before Fast DDS is asked; a valid set comes up secured (an unsecured monitor
# on the same domain receives nothing). Each test makes its own PKI with scripts/make-pki.sh.
# Domains 200-204.
set(FDI_SEC ${CMAKE_CURRENT_SOURCE_DIR}/security)
add_test(NAME security.startup_refused_one_line
  COMMAND bash ${FDI_SEC}/startup_refused.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 200)
add_test(NAME security.secured_health_unsecured_sees_nothing
  COMMAND bash ${FDI_SEC}/secured_health.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 201)
set_tests_properties(security.startup_refused_one_line security.secured_health_unsecured_sees_nothing
  PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 240)
# check_security's cases beyond the end-to-end ones (not yet valid, a CA of the same name, files
# that do not parse, the grant's attribute order and validity), in the service's unit tests.
target_sources(fdi-service-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_security_check.cpp)
