# install() rules and the .deb (CPack): included at the end of the top CMakeLists.txt,
# when every module has been added.
#
#   cmake --install build --prefix /usr/local     # or: cd build && cpack  ->  rgbd-detect_<version>_amd64.deb
#
# Programs: every executable target of modules/ (found by walking their folders, so a new
# module is installed without a change here), except benchmarks (they link
# benchmark::benchmark) and targets with the property RGBD_NO_INSTALL.
include(GNUInstallDirs)
set(RGBD_DOC_DIR ${CMAKE_INSTALL_DATADIR}/doc/rgbd-detect)

function(rgbd_collect_programs dir out)
  set(found "")
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    get_target_property(libs ${t} LINK_LIBRARIES)
    get_target_property(skip ${t} RGBD_NO_INSTALL)
    if(type STREQUAL "EXECUTABLE" AND NOT "benchmark::benchmark" IN_LIST libs AND NOT skip)
      list(APPEND found ${t})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    rgbd_collect_programs(${sub} sub_found)
    list(APPEND found ${sub_found})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

rgbd_collect_programs(${CMAKE_SOURCE_DIR}/modules RGBD_PROGRAMS)
list(SORT RGBD_PROGRAMS)
install(TARGETS ${RGBD_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The list, for test/packaging (it checks that each one is in the package and runs).
string(REPLACE ";" "\n" programs_text "${RGBD_PROGRAMS}")
file(WRITE ${CMAKE_BINARY_DIR}/packaging/programs.txt "${programs_text}\n")

# The default model and prototype the build makes (modules/training, modules/synth).
install(DIRECTORY ${CMAKE_BINARY_DIR}/share/rgbd/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rgbd OPTIONAL)

# Config files: /etc/rgbd. hog-detector.yaml gets the installed model and prototype (the
# compiled-in defaults point into the build tree); the other files go as they are.
file(GLOB config_files ${CMAKE_SOURCE_DIR}/config/*.yaml)
list(REMOVE_ITEM config_files ${CMAKE_SOURCE_DIR}/config/hog-detector.yaml ${CMAKE_SOURCE_DIR}/config/dnn-detector.yaml)
install(FILES ${config_files} ${CMAKE_SOURCE_DIR}/config/systemd/rgbd.env DESTINATION ${RGBD_INSTALL_CONFIG_DIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/config/labels DESTINATION ${RGBD_INSTALL_CONFIG_DIR})
# Units, sysctl file and hog-detector.yaml hold install paths: cmake/InstallStaged.cmake
# writes them at install time, when the prefix is known (cpack installs with /usr).
install(CODE "
  set(RGBD_SOURCE_DIR \"${CMAKE_SOURCE_DIR}\")
  set(RGBD_STAGE_DIR \"${CMAKE_BINARY_DIR}/packaging/stage\")
  set(RGBD_INSTALL_CONFIG_DIR \"${RGBD_INSTALL_CONFIG_DIR}\")
  set(RGBD_DATA_DIR \"${CMAKE_INSTALL_DATADIR}/rgbd\")
  set(RGBD_INSTALLED_NETWORK \"${RGBD_INSTALLED_NETWORK}\")
  include(\"${CMAKE_SOURCE_DIR}/cmake/InstallStaged.cmake\")")

# Docs: the README, docs/ and each module's README (as <module>.md), the systemd notes.
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/docs/DESIGN.md ${CMAKE_SOURCE_DIR}/docs/STACK-NOTES.md
        DESTINATION ${RGBD_DOC_DIR})
install(FILES ${CMAKE_SOURCE_DIR}/config/systemd/README.md DESTINATION ${RGBD_DOC_DIR} RENAME systemd.md)
file(GLOB module_readmes ${CMAKE_SOURCE_DIR}/modules/*/README.md)
foreach(readme ${module_readmes})
  get_filename_component(dir ${readme} DIRECTORY)
  get_filename_component(module ${dir} NAME)
  install(FILES ${readme} DESTINATION ${RGBD_DOC_DIR}/modules RENAME ${module}.md)
endforeach()

# Debian wants a copyright file and a gzipped changelog in the doc folder (lintian errors without).
set(deb_dir ${CMAKE_BINARY_DIR}/packaging/debian)
configure_file(${CMAKE_SOURCE_DIR}/cmake/debian/changelog.in ${deb_dir}/changelog @ONLY)
add_custom_command(OUTPUT ${deb_dir}/changelog.gz
  COMMAND gzip -9n -c ${deb_dir}/changelog > ${deb_dir}/changelog.gz
  DEPENDS ${deb_dir}/changelog)
add_custom_target(deb-changelog ALL DEPENDS ${deb_dir}/changelog.gz)
install(FILES ${CMAKE_SOURCE_DIR}/cmake/debian/copyright ${deb_dir}/changelog.gz DESTINATION ${RGBD_DOC_DIR})

# The .deb. Dependencies: dpkg-shlibdeps reads the programs' libraries (liblcm1,
# libpcl-*, libopencv-*, ...); the rest is what the units and scripts call.
# Conffiles: everything under /etc. postinst makes the `rgbd` system user.
file(GLOB_RECURSE etc_files RELATIVE ${CMAKE_SOURCE_DIR}/config ${CMAKE_SOURCE_DIR}/config/*.yaml ${CMAKE_SOURCE_DIR}/config/labels/*)
set(conffiles "${RGBD_INSTALL_CONFIG_DIR}/rgbd.env\n")
foreach(f ${etc_files})
  string(APPEND conffiles "${RGBD_INSTALL_CONFIG_DIR}/${f}\n")
endforeach()
file(WRITE ${deb_dir}/conffiles "${conffiles}")
foreach(script postinst prerm postrm)
  configure_file(${CMAKE_SOURCE_DIR}/cmake/debian/${script} ${deb_dir}/${script} COPYONLY)
endforeach()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rgbd-detect)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "rgbd-detect developers <rgbd-detect@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "object detection with RGB-D sensors over LCM (ARL-TN-0474)")
# The synopsis is the summary; this is the extended description under it.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "The pipeline of the ARL technical note ARL-TN-0474 as separate processes
talking over LCM: sensor capture (OpenNI2, libfreenect or recordings),
point-cloud filtering, segmentation and HOG detection, with systemd units,
a launcher, a monitor, a viewer, and the message types (C++ headers, a
CMake package and a jar for lcm-spy) for other programs to use.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# DESTDIR staging with prefix /usr: the absolute destinations (/etc/rgbd, /lib/systemd/system)
# land in the package too.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "liblcm-bin, iproute2")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "liblcm-dev, liblcm-java, libjchart2d-java")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${deb_dir}/conffiles ${deb_dir}/postinst ${deb_dir}/prerm ${deb_dir}/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_OUTPUT_FILE_PREFIX ${CMAKE_BINARY_DIR}/packaging)
include(CPack)
