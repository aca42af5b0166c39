# Installs the systemd unit, the dashboard and the example configuration.
install(FILES systemd/ptzcovd.service DESTINATION lib/systemd/system)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION ${PTZCOV_INSTALL_WEBDIR}
        PATTERN "README.md" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/config/ptzcovd.example.json ${PROJECT_SOURCE_DIR}/README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
