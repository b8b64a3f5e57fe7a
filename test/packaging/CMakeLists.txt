# Packaging checks (issue #19): the .deb cpack builds, unpacked into a scratch root
# (build/packaging/root): every program's --help from there, the example consumer built
# against the unpacked package alone, lintian (errors fail) and systemd-analyze verify.
# Each one exits 77 (skipped) with the reason when a tool it needs is missing.
set(script ${CMAKE_CURRENT_SOURCE_DIR}/packaging_check.sh)
set(env RGBD_BUILD=${CMAKE_BINARY_DIR} RGBD_SOURCE=${CMAKE_SOURCE_DIR} RGBD_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
foreach(check deb programs example lintian systemd)
  add_test(NAME packaging.${check} COMMAND ${CMAKE_COMMAND} -E env ${env} bash ${script} ${check})
  set_tests_properties(packaging.${check} PROPERTIES LABELS "packaging" SKIP_RETURN_CODE 77 TIMEOUT 300)
  if(check STREQUAL "deb")
    set_tests_properties(packaging.deb PROPERTIES FIXTURES_SETUP rgbd_deb)
  else()
    set_tests_properties(packaging.${check} PROPERTIES FIXTURES_REQUIRED rgbd_deb)
  endif()
endforeach()
