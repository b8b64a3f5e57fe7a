find_package(GTest REQUIRED)
include(GoogleTest)

# Test support shared by every test folder: where the real data lives, how to
# run processes inside a private network namespace.
add_library(rgbd_testing STATIC support/test_support.cpp)
target_include_directories(rgbd_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(rgbd_testing PUBLIC GTest::gtest rgbd_core)
target_compile_definitions(rgbd_testing PRIVATE
  RGBD_SHARED_DATA_DIR="${RGBD_SHARED_DATA_DIR}"
  RGBD_SHARED_MODELS_DIR="${RGBD_SHARED_MODELS_DIR}"
  RGBD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  RGBD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  RGBD_LCMTYPES_JAR="${RGBD_LCMTYPES_JAR}")

# rgbd_add_test(NAME name SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s])
function(rgbd_add_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE rgbd_testing GTest::gtest_main ${ARG_LIBS})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  # Integration tests stream at 30 Hz: they run alone so that rates are not disturbed.
  set(serial FALSE)
  if("integration" IN_LIST ARG_LABELS)
    set(serial TRUE)
  endif()
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} RUN_SERIAL ${serial}
               SKIP_REGULAR_EXPRESSION "\\\\[  SKIPPED \\\\]")
  # LABELS go on afterwards, from a file ctest reads after the discovered tests: through
  # gtest_discover_tests' PROPERTIES a second label would be read as a property name.
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}_labels.cmake)
  file(WRITE ${labels_file}
       "if(${ARG_NAME}_TESTS)\n  set_tests_properties(\${${ARG_NAME}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endfunction()

set(RGBD_TEST_DIRS "" CACHE STRING "Only these test folders (empty = all)")
file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(child ${children})
  get_filename_component(name ${child} NAME)
  if(RGBD_TEST_DIRS AND NOT name IN_LIST RGBD_TEST_DIRS)
    continue()
  endif()
  if(name STREQUAL "fuzz")
    continue()  # clang-only; built by its own configuration (scripts/fuzz.sh)
  endif()
  if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
