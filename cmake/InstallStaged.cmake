# Run by `cmake --install` / cpack (install(CODE) in cmake/Install.cmake): the files whose
# text holds install paths. CMAKE_INSTALL_PREFIX is the install-time prefix here.
# In: RGBD_SOURCE_DIR, RGBD_STAGE_DIR, RGBD_INSTALL_CONFIG_DIR, RGBD_DATA_DIR (relative).
set(prefix "${CMAKE_INSTALL_PREFIX}")
set(readable OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
# Debian 12 keeps packaged units in /lib/systemd/system; systemd also reads
# /usr/local/lib/systemd/system and /usr/local/lib/sysctl.d for a /usr/local install.
set(unit_dir "${prefix}/lib/systemd/system")
if(prefix STREQUAL "/usr")
  set(unit_dir /lib/systemd/system)
endif()

# The units name their programs and docs under /usr/local/: that becomes the prefix.
file(REMOVE_RECURSE "${RGBD_STAGE_DIR}")
file(GLOB units "${RGBD_SOURCE_DIR}/config/systemd/*.service" "${RGBD_SOURCE_DIR}/config/systemd/*.target")
foreach(unit ${units})
  file(READ "${unit}" text)
  string(REPLACE "/usr/local/" "${prefix}/" text "${text}")
  get_filename_component(name "${unit}" NAME)
  file(WRITE "${RGBD_STAGE_DIR}/units/${name}" "${text}")
endforeach()
file(GLOB staged "${RGBD_STAGE_DIR}/units/*")
file(INSTALL DESTINATION "${unit_dir}" TYPE FILE PERMISSIONS ${readable} FILES ${staged})
file(INSTALL DESTINATION "${prefix}/lib/sysctl.d" TYPE FILE PERMISSIONS ${readable}
     FILES "${RGBD_SOURCE_DIR}/config/systemd/60-rgbd-lcm.conf")

# hog-detector's compiled-in model and prototype are the build tree's: the installed
# config names the installed copies.
file(READ "${RGBD_SOURCE_DIR}/config/hog-detector.yaml" text)
file(WRITE "${RGBD_STAGE_DIR}/hog-detector.yaml" "${text}
# Installed: the package's model and prototype (the compiled-in defaults are the build tree's).
model: ${prefix}/${RGBD_DATA_DIR}/whitened_hog_model.json
prototype: [${prefix}/${RGBD_DATA_DIR}/prototype_backpack.png]
")
# dnn-detector's compiled-in network is the build's (../shared/models): the installed config names
# the package's copy (or, when the build had none, says so: the node then runs without it).
file(READ "${RGBD_SOURCE_DIR}/config/dnn-detector.yaml" text)
if(RGBD_INSTALLED_NETWORK)
  set(network_line "network: ${prefix}/${RGBD_DATA_DIR}/${RGBD_INSTALLED_NETWORK}")
else()
  set(network_line "# network: none was built into the package; give one with network: FILE")
endif()
file(WRITE "${RGBD_STAGE_DIR}/dnn-detector.yaml" "${text}
# Installed: the package's network (the compiled-in default is the build tree's).
${network_line}
")
file(INSTALL DESTINATION "${RGBD_INSTALL_CONFIG_DIR}" TYPE FILE PERMISSIONS ${readable}
     FILES "${RGBD_STAGE_DIR}/hog-detector.yaml" "${RGBD_STAGE_DIR}/dnn-detector.yaml")
