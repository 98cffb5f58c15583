# DDS type support generated from fdi.idl by fastddsgen at build time (never committed).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(FDI_IDL ${CMAKE_CURRENT_SOURCE_DIR}/fdi.idl)
set(FDI_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(FDI_IDL_SOURCES ${FDI_IDL_OUT}/fdi.cxx ${FDI_IDL_OUT}/fdiPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${FDI_IDL_SOURCES} ${FDI_IDL_OUT}/fdi.h ${FDI_IDL_OUT}/fdiPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FDI_IDL_OUT}
  COMMAND ${FASTDDSGEN} -replace -d ${FDI_IDL_OUT} ${FDI_IDL}
  DEPENDS ${FDI_IDL}
  COMMENT "fastddsgen: generating DDS type support from fdi.idl"
  VERBATIM)

# Generated code is compiled without the project's warning set (it is not ours to fix).
add_library(fdi_idl ${FDI_IDL_SOURCES})
add_library(fdi::idl ALIAS fdi_idl)
target_include_directories(fdi_idl SYSTEM PUBLIC ${FDI_IDL_OUT})
target_link_libraries(fdi_idl PUBLIC fastrtps fastcdr)
target_compile_options(fdi_idl PRIVATE -w)
# for users building their own readers (docs/wire-contract.md)
install(FILES ${FDI_IDL} DESTINATION ${CMAKE_INSTALL_DATADIR}/fdi/idl)
