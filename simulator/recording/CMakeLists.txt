# Recording loaders (fdi/recording/recording_io.hpp): multi-unit IMU logs in CSV, plain or
# gzip, into an fdi::Recording, with the column mapping in configs/recordings/*.yaml.
find_package(ZLIB REQUIRED)
add_library(fdi_recording src/format.cpp src/table.cpp src/load.cpp src/list.cpp)
add_library(fdi::recording ALIAS fdi_recording)
target_include_directories(fdi_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_recording PUBLIC fdi::config fdi::simulation PRIVATE ZLIB::ZLIB)
fdi_set_warnings(fdi_recording)
