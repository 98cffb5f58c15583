# Attacks (included by tests/CMakeLists.txt): fdi-forger (tests/tools/forger) forges samples,
# health and commands as any participant of the domain could; the tests show each forgery bites
# without DDS Security and fails with it. Domains 205-213.
set(fdi_attack_domain 205)
# The three forgeries: each bites without security (so the secured run can fail), and with
# security on the unauthenticated forger matches nothing and changes nothing.
foreach(mode channel shift health)
  fdi_add_dds_test(NAME dds.forgery_${mode}_bites_unsecured SCRIPT security/attack_forgery.sh DOMAIN ${fdi_attack_domain}
    ARGS ${mode} off ${PROJECT_SOURCE_DIR} LABELS security)
  math(EXPR fdi_attack_domain "${fdi_attack_domain} + 1")
  fdi_add_dds_test(NAME dds.forgery_${mode}_fails_secured SCRIPT security/attack_forgery.sh DOMAIN ${fdi_attack_domain}
    ARGS ${mode} on ${PROJECT_SOURCE_DIR} LABELS security)
  math(EXPR fdi_attack_domain "${fdi_attack_domain} + 1")
endforeach()
# Role limits: monitor identity cannot write samples, health or commands; sensor identity cannot
# write health (refused at create_datawriter, nothing arrives); the rightful identities can.
fdi_add_dds_test(NAME dds.roles_refuse_monitor_and_sensor_writes SCRIPT security/attack_roles.sh DOMAIN 211
  ARGS ${PROJECT_SOURCE_DIR} LABELS security)
# Another DDS implementation (Cyclone DDS 0.10, C, types by idlc from idl/fdi.idl alone, built
# at test time with cc): the three forgeries bite an unsecured service and change nothing on a
# secured one.
fdi_add_dds_test(NAME dds.cyclone_forger_bites_unsecured SCRIPT security/attack_cyclone.sh DOMAIN 212
  ARGS off ${PROJECT_SOURCE_DIR} LABELS security)
fdi_add_dds_test(NAME dds.cyclone_forger_changes_nothing SCRIPT security/attack_cyclone.sh DOMAIN 213
  ARGS on ${PROJECT_SOURCE_DIR} LABELS security)
