# Issue 15, brief B: operator commands (fdi/command + reply, fdi-ctl) and persisted isolations.
# Included from tests/CMakeLists.txt. Unit tests join the existing executables; the DDS tests use
# domains 215-224.
target_sources(fdi-unit-tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../unit/test_isolation_restore.cpp)
target_sources(fdi-service-tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../unit/test_state_store.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../unit/test_service_commands.cpp)
add_dependencies(fdi-service-tests fdi_strategy_aux_sensor fdi_strategy_parity_glr)
add_dependencies(fdi_dds_tools fdi-ctl)
add_test(NAME dds.commands_restart_clear_switch
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/restart_and_commands.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 215)
set_tests_properties(dds.commands_restart_clear_switch PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 240)
add_test(NAME dds.commands_secured_operator_accepted_monitor_refused
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/secured_commands.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 216)
set_tests_properties(dds.commands_secured_operator_accepted_monitor_refused PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 240)
add_test(NAME dds.state_file_released_refused_located
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/state_files.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs 217)
set_tests_properties(dds.state_file_released_refused_located PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 240)
add_test(NAME cli.fdi_ctl_usage COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/ctl_cli.sh $<TARGET_FILE:fdi-ctl> 218)
set_tests_properties(cli.fdi_ctl_usage PROPERTIES RESOURCE_LOCK fdi_dds TIMEOUT 60)
