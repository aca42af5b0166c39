# ptzcovd: the coverage service (daemon + api), run in the foreground under systemd.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_executable(ptzcovd main.cpp options.cpp secrets.cpp systemd.cpp)
target_link_libraries(ptzcovd PRIVATE ptzcov_flags ptzcov_cli_args ptzcov_daemon ptzcov_fields ptzcov_api
                                      PkgConfig::SYSTEMD)
install(TARGETS ptzcovd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(ptzcovd PRIVATE PTZCOV_VERSION="${PROJECT_VERSION}")
