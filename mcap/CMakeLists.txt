# fdi_mcap: our MCAP writer (fdi-monitor --record) and reader (fdi-sim --replay); no DDS.
# zlib for the CRC32s MCAP asks for (chunks, data section, summary), libzstd to compress chunks.
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
add_library(fdi_mcap STATIC src/mcap_writer.cpp src/mcap_reader.cpp)
target_include_directories(fdi_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_mcap PRIVATE ZLIB::ZLIB PkgConfig::ZSTD)
fdi_set_warnings(fdi_mcap)
