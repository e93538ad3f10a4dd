# Installing and packaging octrace, and its version string.
# - OCTRACE_VERSION (octrace --version, bench reports): the project version and, in a git
#   checkout, `git describe`, regenerated at every build into octrace_version.h.
# - cmake --install: bin/octrace (the shaders are embedded), share/octrace/scenes, the
#   default scene's model under share/octrace/assets/models (the scenes find their models
#   at ../assets/models), and the documents under share/octrace/doc.
# - cpack: a .deb whose dependencies dpkg-shlibdeps finds (dpkg-dev).
set(octrace_version_dir ${PROJECT_BINARY_DIR}/generated)
add_custom_target(octrace_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${octrace_version_dir}/octrace_version.h -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${octrace_version_dir}/octrace_version.h
  COMMENT "octrace version from git describe")
add_dependencies(octrace octrace_version)
target_include_directories(octrace PRIVATE ${octrace_version_dir})

include(GNUInstallDirs)
install(TARGETS octrace RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/octrace/scenes)
# The default scene's model: made from Debian's glmark2-data (GPL-3+), so it may ship.
install(FILES ${PROJECT_SOURCE_DIR}/assets/models/bunny/bunny_336.obj
        DESTINATION ${CMAKE_INSTALL_DATADIR}/octrace/assets/models/bunny OPTIONAL)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/BENCHMARKS.md ${PROJECT_SOURCE_DIR}/FUZZING.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/octrace/doc)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/octrace/doc/docs)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME octrace)
set(CPACK_PACKAGE_VENDOR octrace)
set(CPACK_PACKAGE_CONTACT "octrace maintainers <octrace@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
