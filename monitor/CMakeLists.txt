# fdi-monitor needs only the wire (IDL types, QoS, participant), its dashboard server (fdi_web) and
# its MCAP writer (fdi_mcap): no FDI pipeline.
find_package(nlohmann_json 3 REQUIRED)

# --- fdi_web: the live dashboard's server (fdi-monitor --web; docs/dashboard.md) -------------
# web_server.cpp (Boost.Beast, header-only) and web_assets.cpp, generated at build time by
# cmake/embed_files.cmake from the page's files in web/ (an edited file regenerates it).
set(fdi_web_files index.html app.js style.css)
set(fdi_web_deps "")
foreach(f IN LISTS fdi_web_files)
  list(APPEND fdi_web_deps ${CMAKE_CURRENT_SOURCE_DIR}/web/${f})
endforeach()
string(REPLACE ";" "|" fdi_web_arg "${fdi_web_files}")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/web
          "-DFILES=${fdi_web_arg}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${fdi_web_deps} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the dashboard's page (monitor/web/)" VERBATIM)
add_library(fdi_web STATIC web_server.cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
target_include_directories(fdi_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_web PUBLIC Threads::Threads PRIVATE Boost::headers)
fdi_set_warnings(fdi_web)
# GCC 12 under -fsanitize=thread warns (-Wtsan) that Asio's atomic_thread_fence is invisible to
# TSan: Asio's own fences, inside its headers, not ours (the TSan stage runs no dashboard)
if(FDI_SANITIZE_THREAD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(fdi_web PRIVATE -Wno-tsan)
endif()
# --- end fdi_web ------------------------------------------------------------------------------


# --record's schema is the IDL's text (recorder.hpp), embedded at configure time (again when it
# changes) as a byte array: the file holds quotes, backslashes and '@' of its own.
set(fdi_idl_file ${PROJECT_SOURCE_DIR}/idl/fdi.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${fdi_idl_file})
file(READ ${fdi_idl_file} fdi_idl_hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," fdi_idl_bytes "${fdi_idl_hex}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fdi_idl_text.cpp CONTENT [=[
// Generated from idl/fdi.idl by monitor/CMakeLists.txt: the recordings' schema (recorder.hpp).
#include <string>
namespace fdi::monitor {
namespace { const unsigned char kIdl[] = {@fdi_idl_bytes@}; }
const std::string& fdi_idl_text() {
  static const std::string text(reinterpret_cast<const char*>(kIdl), sizeof kIdl);
  return text;
}
}  // namespace fdi::monitor
]=] @ONLY)

add_executable(fdi-monitor main.cpp monitor_app.cpp json_output.cpp recorder.cpp ${CMAKE_CURRENT_BINARY_DIR}/fdi_idl_text.cpp)
target_link_libraries(fdi-monitor PRIVATE fdi_dds_wire fdi::cli fdi_web fdi_mcap nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
fdi_set_warnings(fdi-monitor)
install(TARGETS fdi-monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# --- fdi_foxglove: the Foxglove WebSocket server (fdi-monitor --foxglove, issue 22 item 4) -----
# foxglove_server.cpp: protocol foxglove.websocket.v1 over Boost.Beast (header-only), its JSON
# with nlohmann_json; tested by tests/web/foxglove_ws.sh with Foxglove's own client.
if(FDI_FOXGLOVE)  # (CMakeLists.txt: not in fdi-monitor yet)
add_library(fdi_foxglove STATIC foxglove_server.cpp)
target_include_directories(fdi_foxglove PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fdi_foxglove PUBLIC Threads::Threads PRIVATE Boost::headers nlohmann_json::nlohmann_json)
fdi_set_warnings(fdi_foxglove)
endif()
# --- end fdi_foxglove -------------------------------------------------------------------------
