# Operator commands (fdi/command + reply, fdi-ctl) and persisted isolations over DDS. Included
# from tests/CMakeLists.txt (their unit tests are in fdi-unit-tests and fdi-service-tests there).
add_dependencies(fdi_dds_tools fdi-ctl)
fdi_add_dds_test(NAME dds.commands_restart_clear_switch SCRIPT commands/restart_and_commands.sh DOMAIN 215)
fdi_add_dds_test(NAME dds.commands_secured_operator_accepted_monitor_refused SCRIPT commands/secured_commands.sh DOMAIN 216)
fdi_add_dds_test(NAME dds.state_file_released_refused_located SCRIPT commands/state_files.sh DOMAIN 217)
# fdi-ctl's arguments and errors (no service: its requests time out on domain 218)
fdi_add_dds_test(NAME cli.fdi_ctl_usage SCRIPT commands/ctl_cli.sh DOMAIN 218 COMMAND_ARGS $<TARGET_FILE:fdi-ctl> 218
  TIMEOUT 60 LABELS cli)
