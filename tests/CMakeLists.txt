find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(fdi_test_main OBJECT unit/test_main.cpp)
target_link_libraries(fdi_test_main PUBLIC Catch2::Catch2)

add_executable(fdi-unit-tests
  unit/test_geometry.cpp unit/test_sensor_model.cpp unit/test_faults.cpp unit/test_filters.cpp
  unit/test_detection.cpp unit/test_statistics.cpp unit/test_config.cpp unit/test_montecarlo.cpp
  unit/test_tables.cpp unit/test_plugins.cpp unit/test_epoch_aligner.cpp unit/test_group_monitor.cpp unit/test_parity.cpp unit/test_parity_glr.cpp unit/test_scenario_units.cpp
  unit/test_recording.cpp unit/test_recording_trial.cpp unit/test_unit_array.cpp unit/test_attitude.cpp
  unit/test_isolation_restore.cpp unit/test_unit_retimer.cpp unit/test_stamped_units.cpp
  unit/test_retimed_recording.cpp)
target_link_libraries(fdi-unit-tests PRIVATE fdi_test_main fdi::simulation fdi::config fdi_config_validate fdi::plugin_host fdi_montecarlo fdi::plugin_sdk fdi::recording Catch2::Catch2)
target_compile_definitions(fdi-unit-tests PRIVATE
  FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FDI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  FDI_TEST_PLUGIN_DIR="${FDI_PLUGIN_OUTPUT_DIR}")
# the tests load these plugins at run time
add_dependencies(fdi-unit-tests fdi_strategy_aux_sensor fdi_strategy_knn_cluster fdi_strategy_five_principal
  fdi_strategy_fixture_ok fdi_strategy_fixture_bad_abi fdi_strategy_fixture_no_entry fdi_strategy_fixture_init_fails
  fdi_strategy_fixture_evaluate_throws fdi_strategy_fixture_wrong_name fdi_strategy_parity_glr fdi_strategy_fixture_abi_4_0
  fdi_strategy_fixture_short_descriptor fdi_strategy_fixture_bad_mask fdi_strategy_imu_array)
fdi_set_warnings(fdi-unit-tests)
# Each TEST_CASE becomes one CTest test. The Monte Carlo reproductions carry the [slow] tag: in
# the release build they are tests labelled `slow`; a sanitizer build (ASan/UBSan, TSan) does
# not register them (the same code paths run there in the other cases, in a fraction of the time).
catch_discover_tests(fdi-unit-tests TEST_SPEC "~[slow]" PROPERTIES TIMEOUT 900)
if(NOT FDI_SANITIZE AND NOT FDI_SANITIZE_THREAD)
  catch_discover_tests(fdi-unit-tests TEST_SPEC "[slow]" PROPERTIES TIMEOUT 900 LABELS slow)
endif()

# The service's pieces alone: engine (no DDS), ingest (its queue and rules, a unit sample's
# channels; two cases over DDS in this process, domains 170 and 193), the wire's names, the state
# store and the commands' rules, the security files' start-up check.
add_executable(fdi-service-tests unit/test_service_engine.cpp unit/test_service_ingest.cpp unit/test_service_wire.cpp
  unit/test_state_store.cpp unit/test_service_commands.cpp unit/test_security_check.cpp unit/sanitizer_fastdds.cpp)
target_link_libraries(fdi-service-tests PRIVATE fdi_test_main fdi_service_dds fdi::simulation Catch2::Catch2)  # the simulation: sensor samples to feed it
target_compile_definitions(fdi-service-tests PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fdi_set_warnings(fdi-service-tests)
add_dependencies(fdi-service-tests fdi_strategy_imu_array fdi_strategy_aux_sensor fdi_strategy_parity_glr)  # the cases load them
catch_discover_tests(fdi-service-tests TEST_PREFIX "service." PROPERTIES TIMEOUT 120)

# CLI behaviour: exit status 2 and a 'file:line: key' message for every malformed config.
add_test(NAME cli.validate_bad_configs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/validate_bad_configs.sh $<TARGET_FILE:fdi-montecarlo>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_configs)
add_test(NAME cli.validate_project_configs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/validate_project_configs.sh $<TARGET_FILE:fdi-montecarlo>
          ${PROJECT_SOURCE_DIR}/configs)
# Library boundaries: what each layer may include (core pure, config without DDS or plugin host).
add_test(NAME cli.layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/layers.sh ${PROJECT_SOURCE_DIR})
# ... and on the build's target graph (cmake --graphviz): monitor and ctl link no runtime or
# simulation library, the service no simulation library, config only core/model.
add_test(NAME cli.target_graph COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/target_graph.sh ${PROJECT_SOURCE_DIR})
add_test(NAME cli.usage_and_help
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/usage_and_help.sh $<TARGET_FILE:fdi-montecarlo>)
# every subcommand of fdi-montecarlo, fdi-geometry and fdi-bench: --help 0, usage errors 2
add_test(NAME cli.usage_errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/usage_errors.sh $<TARGET_FILE:fdi-montecarlo> $<TARGET_FILE:fdi-geometry>
          $<TARGET_FILE:fdi-bench> ${PROJECT_SOURCE_DIR}/configs)
add_test(NAME cli.reproduce_4_1_csv_and_plot
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/reproduce_csv_and_plot.sh $<TARGET_FILE:fdi-montecarlo>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/thesis)
set_tests_properties(cli.reproduce_4_1_csv_and_plot PROPERTIES TIMEOUT 600)
add_test(NAME cli.compare_strategies
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare.sh $<TARGET_FILE:fdi-montecarlo> ${PROJECT_SOURCE_DIR}/configs)
add_test(NAME cli.table_4_7_knife_edge
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/knife_edge.sh $<TARGET_FILE:fdi-montecarlo> ${PROJECT_SOURCE_DIR}/configs)
add_test(NAME cli.switch_strategies_by_config
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/switch_strategies.sh $<TARGET_FILE:fdi-montecarlo> ${PROJECT_SOURCE_DIR}/configs)
# `attitude` on two short real flights: tables, the order of the costs, the figure, bad study files
add_test(NAME cli.attitude_study
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/attitude_study.sh $<TARGET_FILE:fdi-montecarlo> ${PROJECT_SOURCE_DIR})
# `run` on recordings (real data): tables, threads, calibration reports, config errors.
add_test(NAME cli.real_data_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/real_run.sh $<TARGET_FILE:fdi-montecarlo> ${PROJECT_SOURCE_DIR})
# The Monte Carlo runs through the command line are `slow` like the [slow] cases: the release stage
# runs them; the ASan stage (its build at -O0) leaves them out (`-LE slow`), as their code runs
# under ASan in the unit tests.
set_tests_properties(cli.reproduce_4_1_csv_and_plot cli.compare_strategies cli.table_4_7_knife_edge
  cli.switch_strategies_by_config cli.attitude_study cli.real_data_run PROPERTIES LABELS slow)

# DDS tools: arguments and config errors (no network traffic).
add_test(NAME cli.dds_tools
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/dds_tools_cli.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/configs)

# End to end over Fast DDS: service + simulator + monitor as separate processes, each test on
# DDS domains of its own, with a /dev/shm of its own (tests/cmake/FdiDdsTest.cmake): they run
# side by side, except the SERIAL ones (timing that needs a quiet machine).
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/FdiDdsTest.cmake)
# the tools these tests run (the test tools below add theirs)
add_custom_target(fdi_dds_tools ALL DEPENDS fdi-service fdi-sim fdi-monitor)
# test tools, never installed: fdi-garbler (payloads on fdi/sample that do not decode),
# fdi-forger (forged samples, health, commands), fdi-latejoin-probe (joins late N times)
foreach(tool garbler forger latejoin_probe)
  add_subdirectory(tools/${tool})
endforeach()

set(fdi_domain 151)
foreach(strategy aux_sensor knn_cluster five_principal parity_glr parity_glr_cluster)
  fdi_add_dds_test(NAME dds.step_isolated_by_${strategy} SCRIPT integration/e2e_strategy.sh DOMAIN ${fdi_domain}
    ARGS ${strategy})
  math(EXPR fdi_domain "${fdi_domain} + 1")
endforeach()
# Every executable's --version; FDI_DOMAIN_ID's precedence (a service, simulator and monitor
# that meet on a domain given only by the variable); fdi-monitor's exit statuses (--duration
# with nothing received, --expect); fdi-sim --wait-readers with no reader.
fdi_add_dds_test(NAME cli.version_and_domain SCRIPT cli/version_and_domain.sh DOMAIN 227 228 229)
fdi_add_dds_test(NAME dds.late_joiner_gets_current_health SCRIPT integration/late_joiner.sh DOMAIN 161)
# SERIAL: it times the deadline (200 ms) against the liveliness lease (1 s) after a SIGKILL; beside
# other ASan tests on 2 cores the deadline was once seen only after the lease
fdi_add_dds_test(NAME dds.killed_simulator_goes_stale_and_recovers SCRIPT integration/stale_restart.sh DOMAIN 162 SERIAL)
# A simulator and a monitor stopped longer than their participant lease join again (as the
# service does): SERIAL, it times its recoveries after SIGCONT.
fdi_add_dds_test(NAME dds.sim_and_monitor_rejoin_after_stall SCRIPT integration/stall_rejoin.sh DOMAIN 230 SERIAL)
fdi_add_dds_test(NAME dds.bad_samples_counted_never_corrupt SCRIPT integration/bad_samples.sh DOMAIN 163)
fdi_add_dds_test(NAME dds.replayed_imu_log_isolated SCRIPT integration/replay_log.sh DOMAIN 164)
# 3-axis units: a real flight replayed as fdi/unit_sample, one group faulty and one clean; bad
# unit samples counted per channel.
fdi_add_dds_test(NAME dds.replay_flight SCRIPT integration/replay_flight.sh DOMAIN 190)
fdi_add_dds_test(NAME dds.bad_unit_samples_counted SCRIPT integration/bad_unit_samples.sh DOMAIN 191)
fdi_add_dds_test(NAME dds.xml_profile_honoured_or_refused SCRIPT integration/xml_profile.sh DOMAIN 166)
# systemd: the notify protocol (READY, WATCHDOG from the worker loop, STOPPING) and the unit file.
fdi_add_dds_test(NAME dds.systemd_notify_ready_watchdog_stopping SCRIPT integration/systemd_notify.sh DOMAIN 171)
include(GNUInstallDirs)
add_test(NAME cli.systemd_unit_verify
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/systemd_unit_verify.sh ${PROJECT_BINARY_DIR}/service/fdi-service.service ${CMAKE_INSTALL_FULL_BINDIR})
set_tests_properties(cli.systemd_unit_verify PROPERTIES ENVIRONMENT "FDI_SERVICE_BINARY=$<TARGET_FILE:fdi-service>")
# ROS 2: the ROS 2 type support against Debian's rosidl conversion of the .msg files; the
# service's rt/diagnostics and rt/fdi/<group>/imu read as ROS 2 nodes read them (Cyclone DDS, ROS 2's names and QoS).
add_test(NAME ros2.idl_matches_rosidl COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros2/idl_matches_rosidl.py ${PROJECT_SOURCE_DIR})
fdi_add_dds_test(NAME dds.ros2_diagnostics_and_imu_read_as_ros2_nodes_read_them SCRIPT ros2/ros2_outputs.sh DOMAIN 231
  ARGS ${PROJECT_SOURCE_DIR})
# ROS 2 in and out on a real flight: four IMU drivers on their own clocks (fdi-sim --ros2-imu
# --unit-clocks) into the shipped configs/ros2/quadrotor_mimu.yaml; /diagnostics and the
# recovered IMU read by a Cyclone DDS program as a ROS 2 node reads them.
fdi_add_dds_test(NAME dds.ros2_imu_drivers_on_own_clocks_flight SCRIPT ros2/ros2_flight.sh DOMAIN 219
  ARGS ${PROJECT_SOURCE_DIR})
# ROS 2 in from another implementation: four IMU drivers in C on Cyclone DDS (RELIABLE, own
# rates and phases) into the shipped config; the recovered IMU read with ROS 2's default QoS.
fdi_add_dds_test(NAME dds.ros2_cyclone_imu_drivers_isolated SCRIPT ros2/ros2_cyclone_drivers.sh DOMAIN 220
  ARGS ${PROJECT_SOURCE_DIR})
# Interoperability: a reader generated by fastddsgen from the IDL alone (none of our sources).
fdi_add_dds_test(NAME dds.health_readable_by_a_generated_app SCRIPT interop/generated_reader.sh DOMAIN 165
  ARGS ${PROJECT_SOURCE_DIR}/idl/fdi.idl)

# Install and package. Not in the sanitizer build: the example plugin links the installed static
# toolkit, built there with the sanitizer runtime, which a plain third-party build lacks.
# The .deb is CPack's from this very build tree (configured with CMAKE_INSTALL_PREFIX=/usr, as
# scripts/run-tests.sh does; with another prefix the test fails saying so), no build of its own.
if(NOT FDI_SANITIZE)
  fdi_add_dds_test(NAME install.tree_moved_and_example_plugin SCRIPT install/install_tree.sh DOMAIN 180
    COMMAND_ARGS ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 180 TIMEOUT 600 LABELS install)
  # SERIAL: it installs the package into this machine's /usr and /etc (its /etc/fdi/service.yaml is
  # what this /usr build's fdi-service reads without --config) and purges it again
  fdi_add_dds_test(NAME install.deb_installs_runs_purges SCRIPT install/deb_package.sh DOMAIN 181
    COMMAND_ARGS ${PROJECT_SOURCE_DIR} 181 ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/deb TIMEOUT 600 SERIAL LABELS install)
endif()

# DDS Security (start-up, attacks), operator commands and persisted isolations, conflicting
# sources; late joiners, hot standby, hosts from network namespaces, a sharded fleet, metrics,
# fuzzing, chaos: each part registers its tests in its own file (a missing file is an error).
foreach(part security/startup security/attacks commands/commands conflicts/conflicts
             latejoin/latejoin standby/standby multihost/multihost fleet/fleet metrics/metrics fuzz/fuzz chaos/chaos)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
endforeach()

# ---- MCAP recordings: our writer (monitor/mcap_writer.hpp) read by the official readers ----
# mcap_sample (a test tool, never installed) writes Health messages as fdi-monitor --record
# will; tests/js/mcap_check.mjs reads them with @mcap/core (stream and indexed readers) and
# decodes every one with Foxglove's OMG IDL deserializer; whole, truncated and corrupted files.
add_executable(mcap_sample tools/mcap_sample.cpp)
target_link_libraries(mcap_sample PRIVATE fdi_mcap fdi::idl)
target_compile_definitions(mcap_sample PRIVATE FDI_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/fdi.idl")
fdi_set_warnings(mcap_sample)
add_test(NAME mcap.writer_read_by_official_readers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap/writer_read_by_official_readers.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} $<TARGET_FILE:mcap_sample>)
set_tests_properties(mcap.writer_read_by_official_readers PROPERTIES TIMEOUT 120 LABELS mcap)

# --- the live dashboard (fdi-monitor --web, docs/dashboard.md) -------------------------------
# web_demo (never installed): the dashboard's server fed by a scripted fake monitor; the test
# drives Debian's chromium headless on its page (tests/js/dashboard_check.mjs, puppeteer-core):
# the isolation seen within 2 s, no request to another host, no console error, /api/status
# agreeing, stale when the feed stops, back live by itself after a restart. It skips (exit 0,
# "SKIP: ...") without node, tests/js/node_modules or /usr/bin/chromium.
# Release only: under ASan the same server runs in fdi-monitor itself
# (dds.dashboard_shows_step_demo_isolation), and each Beast TU costs a minute at -O0.
if(NOT FDI_SANITIZE)
find_package(nlohmann_json 3 REQUIRED)
add_executable(web_demo tools/web_demo.cpp)
target_link_libraries(web_demo PRIVATE fdi_web nlohmann_json::nlohmann_json Threads::Threads)
fdi_set_warnings(web_demo)
add_test(NAME web.dashboard_in_chromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web/dashboard_in_chromium.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(web.dashboard_in_chromium PROPERTIES TIMEOUT 90 LABELS web SKIP_REGULAR_EXPRESSION "SKIP: "
  ENVIRONMENT "FDI_WEB_DEMO=$<TARGET_FILE:web_demo>")
endif()
# --- end dashboard ----------------------------------------------------------------------------

# fdi-monitor --record on the step demo: the recording read whole by @mcap/core and decoded by
# Foxglove's deserializer, its counts those the monitor printed with --json, the isolation in it;
# and a monitor killed with SIGKILL leaves a file readable up to its last whole chunk.
fdi_add_dds_test(NAME dds.monitor_record_mcap_read_by_foxglove SCRIPT record/monitor_record_mcap.sh DOMAIN 221
  ARGS ${PROJECT_SOURCE_DIR})
# The dashboard on the real pipeline: fdi-monitor --web on the step demo, read by headless
# chromium (sensor 2 ISOLATED within 2 s of the service's isolation, nothing from another host).
fdi_add_dds_test(NAME dds.dashboard_shows_step_demo_isolation SCRIPT web/dashboard_step_demo.sh DOMAIN 222
  ARGS ${PROJECT_SOURCE_DIR})

# --- the Foxglove WebSocket server (fdi-monitor --foxglove, monitor/foxglove_server.hpp) -------
# foxglove_demo (never installed): the server fed with real Health and Recovered samples (their
# CDR, the IDL as schema), isolating channel 1 after 2 s. tests/js/foxglove_check.mjs reads it
# with Foxglove's own client (@foxglove/ws-protocol over ws) and decoder: the advertised channels,
# the isolation decoded within 2 s; a client without the subprotocol refused; a client killed
# mid-stream leaves the server serving the next. Skips (exit 0, "SKIP: ...") without node or
# tests/js/node_modules.
if(FDI_FOXGLOVE AND NOT FDI_SANITIZE)  # release only, as the dashboard's fake feed above; -DFDI_FOXGLOVE=ON
add_executable(foxglove_demo tools/foxglove_demo.cpp)
target_link_libraries(foxglove_demo PRIVATE fdi_foxglove fdi::idl Threads::Threads)
target_compile_definitions(foxglove_demo PRIVATE FDI_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/fdi.idl")
fdi_set_warnings(foxglove_demo)
add_test(NAME web.foxglove_ws_client_sees_isolation
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web/foxglove_ws.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(web.foxglove_ws_client_sees_isolation PROPERTIES TIMEOUT 90 LABELS web SKIP_REGULAR_EXPRESSION "SKIP: "
  ENVIRONMENT "FDI_FOXGLOVE_DEMO=$<TARGET_FILE:foxglove_demo>")
endif()
# --- end Foxglove -----------------------------------------------------------------------------
