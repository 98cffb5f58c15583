# The pure core, in three layers (no DDS, no file or network I/O, no clocks, no threads):
#   model       sensor specs, geometry, the group description, units;
#   runtime     what runs on live data: filters, detection, isolation, recovery, the pipeline,
#               the epoch aligner and the group monitor (depends on model only);
#   simulation  sensor model, faults, trajectories, the Monte Carlo trial (model + runtime).
# Each layer sees only the include directories of the layers below it, so an arrow the other
# way (runtime -> simulation, anything -> DDS) does not compile. tests/cli/layers.sh checks
# the same on the sources.
add_library(fdi_model
  model/src/geometry.cpp model/src/sensor_spec.cpp model/src/filter_spec.cpp
  model/src/group_model.cpp model/src/fault_estimate.cpp model/src/calibration.cpp
  model/src/hardware_signature.cpp)
add_library(fdi::model ALIAS fdi_model)
target_include_directories(fdi_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/model/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fdi_model PUBLIC Eigen3::Eigen)
fdi_set_warnings(fdi_model)

add_library(fdi_runtime
  runtime/src/filters.cpp runtime/src/detection.cpp runtime/src/isolation.cpp runtime/src/parity.cpp
  runtime/src/pipeline.cpp runtime/src/epoch_aligner.cpp runtime/src/group_monitor.cpp
  runtime/src/unit_array.cpp runtime/src/unit_array_alignment.cpp runtime/src/unit_array_calibration.cpp
  runtime/src/unit_array_residuals.cpp runtime/src/unit_array_isolation.cpp
  runtime/src/source_ledger.cpp runtime/src/unit_retimer.cpp)
add_library(fdi::runtime ALIAS fdi_runtime)
target_include_directories(fdi_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/runtime/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fdi_runtime PUBLIC fdi_model PRIVATE Boost::headers)  # chi-square quantile
fdi_set_warnings(fdi_runtime)

add_library(fdi_simulation
  simulation/src/sensor_model.cpp simulation/src/trajectory.cpp simulation/src/faults.cpp
  simulation/src/statistics.cpp simulation/src/montecarlo.cpp simulation/src/recording_trial.cpp
  simulation/src/attitude.cpp simulation/src/retimed_recording.cpp)
add_library(fdi::simulation ALIAS fdi_simulation)
target_include_directories(fdi_simulation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/simulation/include>)
target_link_libraries(fdi_simulation PUBLIC fdi_runtime PRIVATE Boost::headers)  # Beta quantile (eq. 3.9)
fdi_set_warnings(fdi_simulation)
