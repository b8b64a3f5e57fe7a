# Each module folder with a CMakeLists.txt is built: a library with no LCM
# inside plus a thin main.cpp that wires it to LCM.
# RGBD_MODULES (a ;-list of folder names) builds only those, e.g. while one
# module is being worked on and another one does not configure yet.
set(RGBD_MODULES "" CACHE STRING "Only these module folders (empty = all)")
file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(child ${children})
  get_filename_component(name ${child} NAME)
  if(RGBD_MODULES AND NOT name IN_LIST RGBD_MODULES)
    continue()
  endif()
  if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
