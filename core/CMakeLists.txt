# The pure core: no DDS, no file or network I/O, no clocks, no threads.
add_library(fdi_core
  src/geometry.cpp src/sensor_model.cpp src/trajectory.cpp src/faults.cpp
  src/filters.cpp src/detection.cpp src/statistics.cpp src/montecarlo.cpp
  src/isolation.cpp src/pipeline.cpp src/epoch_aligner.cpp src/group_monitor.cpp src/parity.cpp)
add_library(fdi::core ALIAS fdi_core)
target_include_directories(fdi_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_core PUBLIC Eigen3::Eigen PRIVATE Boost::headers)
fdi_set_warnings(fdi_core)
