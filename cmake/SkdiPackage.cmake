# skdi_install_package(NAME <package> NAMESPACE <ns> TARGETS <targets...>
#                      [HEADER_DIRS <folders...>] [DEPENDENCIES <find_dependency lines...>])
# Installs the targets and their headers and writes a CMake package so that a user project can
#   find_package(<package> 0.1 REQUIRED)  and link  <ns>::<target>.
# Each DEPENDENCIES entry is one find_dependency(...) argument list, e.g. "Eigen3 3.4 NO_MODULE".
include(CMakePackageConfigHelpers)
function(skdi_install_package)
  cmake_parse_arguments(ARG "" "NAME;NAMESPACE" "TARGETS;HEADER_DIRS;DEPENDENCIES" ${ARGN})
  install(TARGETS ${ARG_TARGETS} EXPORT ${ARG_NAME}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  foreach(dir IN LISTS ARG_HEADER_DIRS)
    get_filename_component(dir_name ${dir} NAME)
    install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir_name}
      FILES_MATCHING PATTERN "*.h")
  endforeach()
  set(cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/${ARG_NAME})
  install(EXPORT ${ARG_NAME}Targets NAMESPACE ${ARG_NAMESPACE}:: DESTINATION ${cmake_dir})
  set(SKDI_PACKAGE_NAME ${ARG_NAME})
  set(SKDI_PACKAGE_DEPENDENCIES "")
  foreach(dep IN LISTS ARG_DEPENDENCIES)
    string(APPEND SKDI_PACKAGE_DEPENDENCIES "find_dependency(${dep})\n")
  endforeach()
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/PackageConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}Config.cmake INSTALL_DESTINATION ${cmake_dir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}ConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}Config.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}ConfigVersion.cmake DESTINATION ${cmake_dir})
endfunction()
