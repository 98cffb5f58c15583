# Operator commands (fdi/command + reply, fdi-ctl) and persisted isolations. Included from
# tests/CMakeLists.txt. Unit tests join the existing executables; the DDS tests use domains
# 215-218.
target_sources(fdi-unit-tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../unit/test_isolation_restore.cpp)
target_sources(fdi-service-tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../unit/test_state_store.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../unit/test_service_commands.cpp)
add_dependencies(fdi-service-tests fdi_strategy_aux_sensor fdi_strategy_parity_glr)
add_dependencies(fdi_dds_tools fdi-ctl)
fdi_add_dds_test(NAME dds.commands_restart_clear_switch SCRIPT commands/restart_and_commands.sh DOMAIN 215)
fdi_add_dds_test(NAME dds.commands_secured_operator_accepted_monitor_refused SCRIPT commands/secured_commands.sh DOMAIN 216)
fdi_add_dds_test(NAME dds.state_file_released_refused_located SCRIPT commands/state_files.sh DOMAIN 217)
# fdi-ctl's arguments and errors (no service: its requests time out on domain 218)
fdi_add_dds_test(NAME cli.fdi_ctl_usage SCRIPT commands/ctl_cli.sh DOMAIN 218 COMMAND_ARGS $<TARGET_FILE:fdi-ctl> 218
  TIMEOUT 60 LABELS cli)
