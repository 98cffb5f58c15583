# The installed service's config and the .deb.
#
# <sysconfdir>/fdi/service.yaml: configs/service.yaml with its group paths pointed at the
# installed configs (relative to the file, so a moved prefix keeps working). For a /usr install
# (the .deb) that is /etc/fdi/service.yaml, a conffile, which the installed service reads when
# started without --config.
file(READ ${PROJECT_SOURCE_DIR}/configs/service.yaml fdi_service_yaml)
file(RELATIVE_PATH fdi_etc_to_configs ${CMAKE_INSTALL_FULL_SYSCONFDIR}/fdi ${CMAKE_INSTALL_FULL_DATADIR}/fdi/configs)
string(REGEX REPLACE "config: groups/" "config: ${fdi_etc_to_configs}/groups/" fdi_service_yaml "${fdi_service_yaml}")
string(REPLACE "# The FDI service's default config" "# The installed FDI service's config (from configs/service.yaml; edit freely)" fdi_service_yaml "${fdi_service_yaml}")
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/etc/service.yaml CONTENT "${fdi_service_yaml}")
# GNUInstallDirs makes only the FULL variable /etc for a /usr prefix: install there then, and
# relative to the prefix otherwise (so that cmake --install --prefix P stays inside P).
if(CMAKE_INSTALL_FULL_SYSCONFDIR STREQUAL "/etc")
  set(fdi_etc_destination /etc/fdi)
else()
  set(fdi_etc_destination ${CMAKE_INSTALL_SYSCONFDIR}/fdi)
endif()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/etc/service.yaml DESTINATION ${fdi_etc_destination})

# <datadir>/doc/fdi: the licence, the Debian copyright file (DEP-5; it names the CC BY 4.0 data
# some figures and tables are computed from), the README and every doc under docs/ (the unit's
# Documentation= points at service.md), with figures/ and results/ beside them so the docs'
# figures and the tables they cite are there too (results/: ~3 MB of CSV, Markdown and PNG).
set(fdi_doc_dir ${CMAKE_INSTALL_DATADIR}/doc/fdi)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/debian/copyright DESTINATION ${fdi_doc_dir})
file(GLOB fdi_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)  # changelog.md among them
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/NOTICE ${PROJECT_SOURCE_DIR}/README.md ${fdi_docs}
  DESTINATION ${fdi_doc_dir})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/figures ${PROJECT_SOURCE_DIR}/docs/results DESTINATION ${fdi_doc_dir})
# The PKI maker docs/security.md has users run: <datadir>/fdi/scripts/make-pki.sh, under the name it
# has in the source tree (so its usage text and the docs hold in both); an administrator's one-off
# set-up step that writes keys, so not on every user's PATH.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/make-pki.sh DESTINATION ${CMAKE_INSTALL_DATADIR}/fdi/scripts)

# cpack -G DEB in a build configured with -DCMAKE_INSTALL_PREFIX=/usr (scripts/make-deb.sh).
set(CPACK_PACKAGE_NAME fdi)
set(CPACK_PACKAGE_VENDOR "fdi_redundant_inertial")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Fault detection and isolation service for redundant inertial sensors (Fast DDS)")
set(CPACK_PACKAGE_DESCRIPTION "fdi-service watches redundant gyros and accelerometers over DDS, isolates a faulty channel with a plugin strategy and publishes health and recovered measurements; with fdi-sim, fdi-monitor, fdi-ctl, fdi-montecarlo, fdi-geometry, the strategy plugins, the DDS Security PKI maker and the plugin SDK (find_package(fdi)).")
set(CPACK_PACKAGE_CONTACT "FDI maintainers <fdi-maintainers@lists.example.org>")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CPACK_PACKAGE_CONTACT}")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)   # the runtime libraries (Fast DDS, yaml-cpp, ...) as Depends
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "gnuplot-nox, libeigen3-dev, libboost-dev")  # plots; building plugins
configure_file(debian/conffiles.in ${CMAKE_CURRENT_BINARY_DIR}/debian/conffiles @ONLY)
configure_file(debian/postinst.in ${CMAKE_CURRENT_BINARY_DIR}/debian/postinst @ONLY)
configure_file(debian/prerm.in ${CMAKE_CURRENT_BINARY_DIR}/debian/prerm @ONLY)
configure_file(debian/postrm.in ${CMAKE_CURRENT_BINARY_DIR}/debian/postrm @ONLY)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_BINARY_DIR}/debian/conffiles ${CMAKE_CURRENT_BINARY_DIR}/debian/postinst
  ${CMAKE_CURRENT_BINARY_DIR}/debian/prerm ${CMAKE_CURRENT_BINARY_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_GENERATOR DEB)
include(CPack)
