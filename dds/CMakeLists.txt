# The DDS wire every program shares (include prefix fdi/dds/).
#   fdi_dds_wire  the IDL types and Fast DDS: QoS, the participant and its topics, readers and
#                 writers (domain.hpp), the IDL's names (wire.hpp), the group content filter,
#                 the start-up check of DDS Security files, type supports that never throw on a
#                 bad payload (guarded_type.hpp), the tools' --domain/--security options (cli.hpp).
#                 No FDI pipeline: fdi-monitor and fdi-ctl link only this.
#   fdi_dds       the core <-> IDL conversions (convert.hpp), for the service and the simulator.
find_package(OpenSSL REQUIRED)
add_library(fdi_dds_wire src/wire.cpp src/domain.cpp src/group_filter.cpp src/security_check.cpp src/stall_clock.cpp)
add_library(fdi::dds_wire ALIAS fdi_dds_wire)
target_include_directories(fdi_dds_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_dds_wire PUBLIC fdi::idl fdi::ros2_idl fdi::cli fdi::config Threads::Threads PRIVATE OpenSSL::Crypto)
fdi_set_warnings(fdi_dds_wire)

add_library(fdi_dds src/convert.cpp)
add_library(fdi::dds ALIAS fdi_dds)
target_link_libraries(fdi_dds PUBLIC fdi_dds_wire fdi::config fdi::runtime fdi::paths)
fdi_set_warnings(fdi_dds)
