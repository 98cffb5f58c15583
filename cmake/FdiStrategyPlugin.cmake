# fdi_add_strategy_plugin(<strategy name> SOURCES <files>... [DEFINES <defs>...]
#                         [OUTPUT_DIRECTORY <dir>] [INSTALL_DESTINATION <dir>] [NO_INSTALL])
#
# Builds an isolation-strategy plugin the FDI host can load: a MODULE library named
# fdi_strategy_<name>.so (the file name the host looks for), with hidden symbols (only
# fdi_plugin_entry is exported), every link dependency resolved now (--no-undefined) and the
# static libraries it links kept private to it (--exclude-libs). It links fdi::plugin_sdk; link
# fdi::runtime as well to use the toolkit (ParitySpace, Confirmations, TriadIsolator, ...).
#
# Installed into INSTALL_DESTINATION (default: FDI_PLUGIN_INSTALL_DIR, lib/fdi/plugins under
# your install prefix): installed into the same prefix as fdi, the service finds it by name;
# elsewhere, add its directory to FDI_PLUGIN_PATH. Used by this project's own plugins and, from
# the installed package (find_package(fdi)), by third-party ones: one rule for both.
include_guard(GLOBAL)
if(NOT DEFINED FDI_PLUGIN_INSTALL_DIR)
  include(GNUInstallDirs)
  set(FDI_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/fdi/plugins)
endif()

function(fdi_add_strategy_plugin name)
  cmake_parse_arguments(P "NO_INSTALL" "OUTPUT_DIRECTORY;INSTALL_DESTINATION" "SOURCES;DEFINES" ${ARGN})
  if(NOT P_SOURCES)
    message(FATAL_ERROR "fdi_add_strategy_plugin(${name}): SOURCES is required")
  endif()
  if(NOT name MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "fdi_add_strategy_plugin(${name}): a strategy name is lower case letters, digits and _")
  endif()
  set(target fdi_strategy_${name})
  add_library(${target} MODULE ${P_SOURCES})
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME fdi_strategy_${name}
    CXX_VISIBILITY_PRESET hidden C_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    POSITION_INDEPENDENT_CODE ON)
  if(P_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIRECTORY})
  endif()
  target_compile_features(${target} PRIVATE cxx_std_17)
  target_compile_definitions(${target} PRIVATE ${P_DEFINES})
  # FDI_FUZZ (clang): the sanitizer runtimes are linked into the executable only, so a plugin's
  # __asan_*/__ubsan_* symbols resolve at dlopen: no --no-undefined there
  target_link_libraries(${target} PRIVATE fdi::plugin_sdk -Wl,--exclude-libs,ALL $<$<NOT:$<BOOL:${FDI_FUZZ}>>:-Wl,--no-undefined>)
  if(NOT P_NO_INSTALL)
    if(NOT P_INSTALL_DESTINATION)
      set(P_INSTALL_DESTINATION ${FDI_PLUGIN_INSTALL_DIR})
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION ${P_INSTALL_DESTINATION})
  endif()
endfunction()
