# Each module folder with a CMakeLists.txt is built: a library with no LCM
# inside plus a thin main.cpp that wires it to LCM.
# RGBD_MODULES (a ;-list of folder names) builds only those, e.g. while one
# module is being worked on and another one does not configure yet.
set(RGBD_MODULES "" CACHE STRING "Only these module folders (empty = all)")

# rgbd_modules_configured(<var> <folder>...): <var> is TRUE when every named module folder is
# configured (RGBD_MODULES empty or naming it). A module that composes others asks before it
# defines its targets: the folders are added in name order, so if(TARGET) misses a later one.
function(rgbd_modules_configured out)
  set(ok TRUE)
  foreach(m ${ARGN})
    if(RGBD_MODULES AND NOT m IN_LIST RGBD_MODULES)
      set(ok FALSE)
    endif()
  endforeach()
  set(${out} ${ok} PARENT_SCOPE)
endfunction()
# What rgbd_pipeline (the offline filter + segment of one frame) is built from.
set(RGBD_PIPELINE_MODULES pipeline cloud-filter segmenter)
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
