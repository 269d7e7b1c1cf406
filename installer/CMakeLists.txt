# Desktop integration and the Debian package (CPack): `cpack -G DEB` in the build folder
# makes cairn_<version>_<arch>.deb with the console, the robot firmware host build,
# the .desktop entry and the icon.
install(FILES cairn.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES cairn.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/resources/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn)

set(CPACK_PACKAGE_NAME "cairn")
set(CPACK_PACKAGE_VENDOR "Cairn developers")
set(CPACK_PACKAGE_CONTACT "Cairn developers <dev@cairn.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Operator console for teams of mapping robots")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR "DEB")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # runtime dependencies from the linked libraries
set(CPACK_STRIP_FILES ON)
include(CPack)
