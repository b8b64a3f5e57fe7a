# rgbd_add_lcmtypes(TARGET <name> JAR <jar-target> FILES <.lcm...>)
# Generates C++ headers (an INTERFACE library) and, when a JDK is present, a
# jar of Java classes for lcm-spy. LCM 1.3.1 has no lcm_wrap_types, so the
# rules are written here around `lcm-gen --lazy`.
function(rgbd_add_lcmtypes)
  cmake_parse_arguments(ARG "" "TARGET;JAR" "FILES" ${ARGN})
  set(cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/cpp)
  set(java_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(hpps "")
  set(javas "")
  foreach(lcm_file ${ARG_FILES})
    get_filename_component(abs ${lcm_file} ABSOLUTE)
    file(STRINGS ${abs} pkg_line REGEX "^package ")
    string(REGEX REPLACE "^package +([a-zA-Z0-9_.]+).*" "\\1" pkg "${pkg_line}")
    string(REPLACE "." "/" pkg_path "${pkg}")
    file(STRINGS ${abs} struct_lines REGEX "^struct ")
    foreach(line ${struct_lines})
      string(REGEX REPLACE "^struct +([a-zA-Z0-9_]+).*" "\\1" type "${line}")
      list(APPEND hpps_${lcm_file} ${cpp_dir}/${pkg_path}/${type}.hpp)
      list(APPEND javas_${lcm_file} ${java_dir}/${pkg_path}/${type}.java)
    endforeach()
    add_custom_command(
      OUTPUT ${hpps_${lcm_file}}
      COMMAND ${LCM_GEN} --lazy -x --cpp-hpath ${cpp_dir} ${abs}
      DEPENDS ${abs}
      COMMENT "lcm-gen C++ ${lcm_file}")
    list(APPEND hpps ${hpps_${lcm_file}})
    list(APPEND javas ${javas_${lcm_file}})
    list(APPEND abs_files ${abs})
  endforeach()
  add_custom_target(${ARG_TARGET}_gen DEPENDS ${hpps})
  add_library(${ARG_TARGET} INTERFACE)
  add_dependencies(${ARG_TARGET} ${ARG_TARGET}_gen)
  target_include_directories(${ARG_TARGET} INTERFACE ${cpp_dir})
  target_link_libraries(${ARG_TARGET} INTERFACE PkgConfig::LCM)

  if(Java_JAVAC_EXECUTABLE AND LCM_JAR AND ARG_JAR)
    set(jar ${CMAKE_BINARY_DIR}/share/java/${ARG_JAR}.jar)
    set(classes ${CMAKE_CURRENT_BINARY_DIR}/classes)
    add_custom_command(
      OUTPUT ${jar}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_dir} ${classes}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${java_dir} ${classes} ${CMAKE_BINARY_DIR}/share/java
      COMMAND ${LCM_GEN} -j --jpath ${java_dir} ${abs_files}
      COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -source 8 -target 8 -cp ${LCM_JAR} -d ${classes} ${javas}
      COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${classes} .
      DEPENDS ${abs_files}
      COMMENT "lcm-gen Java + jar ${ARG_JAR}.jar (for lcm-spy)")
    add_custom_target(${ARG_JAR} ALL DEPENDS ${jar})
    set(RGBD_LCMTYPES_JAR ${jar} CACHE INTERNAL "jar of the project's LCM types")
  else()
    message(WARNING "No javac or lcm.jar: the LCM types jar for lcm-spy is not built")
  endif()
endfunction()
