# The one generic YAML reader (fdi/config/reader.hpp: Node, Document, ConfigError; yaml-cpp
# stays inside) and the schemas several programs share: sensor model, group, the wire-group
# entry, DDS Security files. It depends on core/model only: each program's own schema lives
# next to it (service/engine/, simulator/config/ for faults and trajectories, simulator/sim/,
# simulator/montecarlo/). No plugin host, no libdl, no DDS here.
add_library(fdi_config src/reader.cpp src/group_config.cpp src/wire_group.cpp src/security_config.cpp)
add_library(fdi::config ALIAS fdi_config)
target_include_directories(fdi_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_config PUBLIC fdi::model PRIVATE yaml-cpp)
fdi_set_warnings(fdi_config)
