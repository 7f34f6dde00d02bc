# `cmake --install BUILD --prefix P` gives an installation, not a build tree (docs/DEPLOYMENT.md):
#   P/bin/                      every program (installed by vdt_add_executable; those not built are skipped)
#   P/etc/vdt/                  the configs (/etc/vdt when P is /usr), their paths to data rewritten to point into
#                               the installation, relative to the config file, so the tree can be moved whole
#   P/share/vdt/dds_profiles.xml  the default DDS profiles (found by the programs from bin/../share/vdt)
#   P/share/vdt/dds/            every DDS profile file (site.xml: LAN and Discovery Server; secure profiles)
#   P/share/vdt/data/           the AeroDBs and datasets (data/ and the built kp2_aerodb.json)
#   P/share/vdt/hosts/          the per-host launch files; P/share/vdt/pki/ the PKI script
#   P/lib/systemd/system/       the unit templates, their paths set to P
include(GNUInstallDirs)

install(FILES ${PROJECT_SOURCE_DIR}/config/dds/profiles.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/vdt
        RENAME dds_profiles.xml)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/dds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vdt/dds)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vdt/data)
install(FILES ${CMAKE_BINARY_DIR}/data/kp2_aerodb.json DESTINATION ${CMAKE_INSTALL_DATADIR}/vdt/data OPTIONAL)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/hosts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vdt/hosts)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/deploy/pki/make-pki.sh DESTINATION ${CMAKE_INSTALL_DATADIR}/vdt/pki)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/pki/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vdt/pki
        FILES_MATCHING PATTERN "*.xml" PATTERN "*.cnf" PATTERN "*.txt")

install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/vdt.env.example DESTINATION ${CMAKE_INSTALL_DATADIR}/vdt)
install(FILES ${PROJECT_SOURCE_DIR}/docs/DEPLOYMENT.md DESTINATION ${CMAKE_INSTALL_DATADIR}/vdt/doc OPTIONAL)

# Configs and units depend on where the installation is, which is known only at install time (--prefix).
install(CODE "
  set(VDT_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
  set(VDT_DATADIR \"${CMAKE_INSTALL_DATADIR}\")
  set(VDT_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  include(\"${PROJECT_SOURCE_DIR}/cmake/VdtInstallConfigs.cmake\")
")

# A Debian package by `cpack -G DEB` in the build directory (optional).
set(CPACK_PACKAGE_NAME aam-vdt)
set(CPACK_PACKAGE_VENDOR "AAM-VDT")
set(CPACK_PACKAGE_CONTACT "AAM-VDT maintainers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fastdds-tools, openssl")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "iptables, faketime")
set(CPACK_GENERATOR DEB)
include(CPack)
