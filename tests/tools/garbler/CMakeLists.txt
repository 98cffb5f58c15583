# fdi-garbler (a test tool, never installed): payloads on fdi/sample that do not decode
# (dds.bad_samples_counted_never_corrupt).
add_executable(fdi-garbler garbler.cpp)
target_link_libraries(fdi-garbler PRIVATE fdi_dds_wire)
fdi_set_warnings(fdi-garbler)
add_dependencies(fdi_dds_tools fdi-garbler)
