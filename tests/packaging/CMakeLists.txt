# The Debian package and the unit, for real: packaging.deb (the fixture) packs this build
# directory's binaries with `cpack -G DEB`; the others check the package (contents, lintian, the
# unit's verify and security rating), install and purge it, and run the daemon under the unit's
# sandbox, the last two in a throwaway systemd root (lib.sh: root, unshare and systemd needed,
# else they skip saying why). Sanitizer builds leave them out: the package ships release
# binaries, and a sanitizer's runtime is no guest of the unit's system call filter.
if(PTZCOV_SANITIZE)
  return()
endif()
set(_deb_dir ${CMAKE_BINARY_DIR}/packaging-deb)
set(_env PTZCOV_DEB_DIR=${_deb_dir} PTZCOV_SOURCE_DIR=${PROJECT_SOURCE_DIR}
         PTZCOV_BIN=$<TARGET_FILE:ptzcov>)
add_test(NAME packaging.deb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make-deb.sh ${CMAKE_BINARY_DIR} ${_deb_dir})
set_tests_properties(packaging.deb PROPERTIES FIXTURES_SETUP packaging_deb LABELS packaging
                                              SKIP_RETURN_CODE 77 TIMEOUT 300)
# name:script:timeout (s)
foreach(entry "contents:contents.sh:60" "lintian:lintian.sh:300" "unit:unit.sh:60"
              "install_purge:install_purge.sh:180" "hardened_daemon:hardened_daemon.sh:240")
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 script)
  list(GET entry 2 timeout)
  add_test(NAME packaging.${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  set_tests_properties(packaging.${name} PROPERTIES FIXTURES_REQUIRED packaging_deb
                       ENVIRONMENT "${_env}" LABELS packaging SKIP_RETURN_CODE 77
                       TIMEOUT ${timeout})
endforeach()
# One throwaway systemd at a time: both share the host's cgroup tree and loopback.
set_tests_properties(packaging.install_purge packaging.hardened_daemon PROPERTIES
                     RESOURCE_LOCK ptzcov_sdboot)
