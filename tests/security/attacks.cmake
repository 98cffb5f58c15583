# Issue 15's attacks (included by tests/CMakeLists.txt): fdi-forger, a test tool never
# installed, forges samples, health and commands as any participant of the domain could; the
# tests show each forgery bites without DDS Security and fails with it. Domains 205-214.
add_executable(fdi-forger ${CMAKE_CURRENT_SOURCE_DIR}/tools/forger/forger.cpp)
target_link_libraries(fdi-forger PRIVATE fdi_dds_wire fdi::config Threads::Threads)
fdi_set_warnings(fdi-forger)

set(fdi_attack_tests)
set(fdi_attack_domain 205)
# The three forgeries of issue 15: each bites without security (so the secured run can fail),
# and with security on the unauthenticated forger matches nothing and changes nothing.
foreach(mode channel shift health)
  add_test(NAME dds.forgery_${mode}_bites_unsecured
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/attack_forgery.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs
            ${fdi_attack_domain} ${mode} off ${PROJECT_SOURCE_DIR})
  math(EXPR fdi_attack_domain "${fdi_attack_domain} + 1")
  add_test(NAME dds.forgery_${mode}_fails_secured
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/attack_forgery.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs
            ${fdi_attack_domain} ${mode} on ${PROJECT_SOURCE_DIR})
  math(EXPR fdi_attack_domain "${fdi_attack_domain} + 1")
  list(APPEND fdi_attack_tests dds.forgery_${mode}_bites_unsecured dds.forgery_${mode}_fails_secured)
endforeach()
# Role limits: monitor identity cannot write samples, health or commands; sensor identity cannot
# write health (refused at create_datawriter, nothing arrives); the rightful identities can.
add_test(NAME dds.roles_refuse_monitor_and_sensor_writes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/attack_roles.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs
          211 ${PROJECT_SOURCE_DIR})
list(APPEND fdi_attack_tests dds.roles_refuse_monitor_and_sensor_writes)
# Another DDS implementation (Cyclone DDS 0.10, C, types by idlc from idl/fdi.idl alone, built
# at test time with cc): the three forgeries bite an unsecured service and change nothing on a
# secured one.
add_test(NAME dds.cyclone_forger_bites_unsecured
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/attack_cyclone.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs
          212 off ${PROJECT_SOURCE_DIR})
add_test(NAME dds.cyclone_forger_changes_nothing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/attack_cyclone.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs
          213 on ${PROJECT_SOURCE_DIR})
list(APPEND fdi_attack_tests dds.cyclone_forger_bites_unsecured dds.cyclone_forger_changes_nothing)
set_tests_properties(${fdi_attack_tests} PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 240)
add_dependencies(fdi_dds_tools fdi-forger)
