# The shell library: configuration loading (yaml-cpp stays inside it).
add_library(fdi_shell src/config.cpp)
add_library(fdi::shell ALIAS fdi_shell)
target_include_directories(fdi_shell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi_shell PUBLIC fdi::core PRIVATE yaml-cpp)
fdi_set_warnings(fdi_shell)
