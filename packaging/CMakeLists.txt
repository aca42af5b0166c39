# Install rules (the unit, the dashboard, the config, the service user, the docs) and the Debian
# package CPack builds from them (`cpack -G DEB` in the build directory; scripts/build-deb.sh).
# The layout is the one packaging/README.md describes: /usr/bin, /usr/share/ptzcov/web,
# /etc/ptzcov, /lib/systemd/system, /usr/lib/sysusers.d, /usr/share/doc/ptzcov.
if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  # The package puts the dashboard in /usr/share/ptzcov/web; ptzcovd's default web root is
  # compiled from the prefix, so a package built from this tree would look elsewhere.
  message(STATUS "packaging: CMAKE_INSTALL_PREFIX is ${CMAKE_INSTALL_PREFIX}, not /usr: a .deb "
                 "built here has ptzcovd look for its dashboard in ${PTZCOV_INSTALL_FULL_WEBDIR}")
endif()

# The unit and /etc go to absolute places: Debian 12 keeps units in /lib/systemd/system (lintian
# refuses /usr/lib/systemd/system) and configuration in /etc, whatever the prefix.
install(FILES systemd/ptzcovd.service DESTINATION /lib/systemd/system)
install(FILES sysusers.d/ptzcov.conf DESTINATION lib/sysusers.d)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION ${PTZCOV_INSTALL_WEBDIR}
        PATTERN "README.md" EXCLUDE)
# The config holds the cameras' passwords: never world-readable, not even between unpacking and
# postinst (which gives it to group ptzcov, created only then).
install(FILES ${PROJECT_SOURCE_DIR}/config/ptzcovd.example.json DESTINATION /etc/ptzcov
        RENAME ptzcovd.json PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ)

# /usr/share/doc/ptzcov: the READMEs, docs/*.md, the example config, and what Debian asks for:
# changelog.Debian.gz (gzip -n: no time stamp, so the same tree gives the same bytes) and a
# machine-readable copyright file.
set(_changelog ${CMAKE_CURRENT_SOURCE_DIR}/debian/changelog)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_changelog})
execute_process(COMMAND gzip -9nc ${_changelog}
                OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian.gz
                RESULT_VARIABLE _gzip_status)
if(NOT _gzip_status EQUAL 0)
  message(FATAL_ERROR "packaging: gzip ${_changelog} failed: ${_gzip_status}")
endif()
file(GLOB _ptzcov_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/config/ptzcovd.example.json ${PROJECT_SOURCE_DIR}/README.md
              ${_ptzcov_docs} ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian.gz debian/copyright
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME README.packaging.md)

# The package. Its dependencies are the shared libraries' packages (dpkg-shlibdeps) and systemd
# (the unit's settings, systemd-sysusers in postinst).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ptzcov)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "ptzcov maintainers <maintainers@users.noreply.ptzcov.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "coverage control of PTZ camera networks")
# The long description, below the summary (CPack indents its lines; lintian wants them short).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "ptzcovd steers a site's pan-tilt-zoom cameras (ONVIF, Axis VAPIX, Hikvision
ISAPI) so that together they cover the site by its event density (conic
Voronoi laws), with a REST/WebSocket API and a web dashboard. ptzcov is its
command-line companion: simulation, planning, camera probes and a camera
simulator.")
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION net)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd (>= 247)")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
                                               GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
include(CPack)
