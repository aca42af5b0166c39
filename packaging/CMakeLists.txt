# Installs the systemd unit, the dashboard and the example configuration.
include(GNUInstallDirs)
install(FILES systemd/ptzcovd.service DESTINATION lib/systemd/system)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ptzcov/web
        PATTERN "README.md" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/config/ptzcovd.example.json ${PROJECT_SOURCE_DIR}/README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
