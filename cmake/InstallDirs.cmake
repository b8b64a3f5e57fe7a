# Where an installed rgbd-detect finds its config files. Included before common/, whose
# configDir() falls back to it for a program outside the build tree (cmake/Install.cmake
# installs config/ there).
set(RGBD_INSTALL_CONFIG_DIR /etc/rgbd CACHE PATH
    "Config files of the installed programs (absolute; the .deb's conffiles)")
