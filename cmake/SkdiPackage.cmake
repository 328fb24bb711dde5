# skdi_install_package(NAME <package> NAMESPACE <ns> TARGETS <targets...>
#                      [HEADER_DIRS <folders...>] [DEPENDENCIES <find_dependency lines...>])
# Installs the targets and their headers and writes a CMake package so that a user project can
#   find_package(<package> 0.1 REQUIRED)  and link  <ns>::<target>.
# HEADER_DIRS: each folder's *.h files are installed, with their subfolders, to
#   include/<folder name>/ (so "hfm/rotor/rotor.h" stays "hfm/rotor/rotor.h").
#
# The package's find_dependency() lines are derived from the link interface of TARGETS
# (PUBLIC and, for static libraries, the PRIVATE ones CMake exports as $<LINK_ONLY:...>):
#  - a target of this project installed by an earlier skdi_install_package() call -> that
#    package (e.g. hfm -> find_dependency(skdi_common 0.1));
#  - an imported target -> the find_package() arguments in _skdi_external_package() below;
#    an imported target not listed there is a configure error, so a dependency cannot be
#    forgotten (add it to the table);
#  - skdi_warnings (our warning flags) is made build-only ($<BUILD_INTERFACE:...>): it is not
#    installed and users must not inherit our warnings.
# So adding a library to a package is one TARGETS entry. DEPENDENCIES adds find_dependency()
# argument lists the link interface does not show (each entry one list, "Foo 1.2 NO_MODULE").
include(CMakePackageConfigHelpers)

# find_package() arguments of the package that provides imported target `target`; empty if
# unknown. Versions as the top-level CMakeLists.txt asks for them.
function(_skdi_external_package target out_var)
  set(package "")
  if(target STREQUAL "Eigen3::Eigen")
    set(package "Eigen3 3.4 NO_MODULE")
  elseif(target STREQUAL "MPI::MPI_CXX")
    set(package "MPI COMPONENTS CXX")
  elseif(target STREQUAL "protobuf::libprotobuf")
    set(package "Protobuf")
  elseif(target STREQUAL "cppzmq" OR target STREQUAL "cppzmq-static")
    set(package "cppzmq")
  elseif(target STREQUAL "Threads::Threads")
    set(package "Threads")
  elseif(target STREQUAL "tomlplusplus::tomlplusplus")
    set(package "tomlplusplus 3")
  elseif(target STREQUAL "nlohmann_json::nlohmann_json")
    set(package "nlohmann_json 3")
  endif()
  set(${out_var} "${package}" PARENT_SCOPE)
endfunction()

function(skdi_install_package)
  cmake_parse_arguments(ARG "" "NAME;NAMESPACE" "TARGETS;HEADER_DIRS;DEPENDENCIES" ${ARGN})
  set(version "${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}")
  set(dependencies "")
  foreach(target IN LISTS ARG_TARGETS)
    set_property(GLOBAL PROPERTY SKDI_PACKAGE_OF_${target} ${ARG_NAME})
  endforeach()
  foreach(target IN LISTS ARG_TARGETS)
    get_target_property(interface ${target} INTERFACE_LINK_LIBRARIES)
    if(NOT interface)
      set(interface "")
    endif()
    set(new_interface "")
    foreach(entry IN LISTS interface)
      set(lib "${entry}")
      if(lib MATCHES "^\\$<LINK_ONLY:(.*)>$")
        set(lib "${CMAKE_MATCH_1}")
      endif()
      if(lib STREQUAL "skdi_warnings")
        string(REPLACE "skdi_warnings" "$<BUILD_INTERFACE:skdi_warnings>" entry "${entry}")
      elseif(lib MATCHES "^\\$<BUILD_INTERFACE:")
        # Build tree only: not exported.
      elseif(lib MATCHES "^\\$<")
        message(FATAL_ERROR "skdi_install_package(${ARG_NAME}): cannot tell which package "
          "provides '${entry}' in the link interface of ${target}; extend cmake/SkdiPackage.cmake")
      elseif(TARGET ${lib})
        get_target_property(aliased ${lib} ALIASED_TARGET)
        if(aliased)
          set(lib ${aliased})
        endif()
        get_property(package GLOBAL PROPERTY SKDI_PACKAGE_OF_${lib})
        get_target_property(imported ${lib} IMPORTED)
        if(package)
          if(NOT package STREQUAL ARG_NAME)
            list(APPEND dependencies "${package} ${version}")
          endif()
        elseif(imported)
          _skdi_external_package(${lib} package)
          if(package STREQUAL "")
            message(FATAL_ERROR "skdi_install_package(${ARG_NAME}): ${target} links imported "
              "target ${lib}; add the package that provides it to _skdi_external_package() in "
              "cmake/SkdiPackage.cmake so that find_package(${ARG_NAME}) finds it")
          endif()
          list(APPEND dependencies "${package}")
        else()
          message(FATAL_ERROR "skdi_install_package(${ARG_NAME}): ${target} links ${lib}, a "
            "target of this project in no package; install it with skdi_install_package() "
            "first (or add it to this package's TARGETS)")
        endif()
      endif()
      list(APPEND new_interface "${entry}")
    endforeach()
    set_property(TARGET ${target} PROPERTY INTERFACE_LINK_LIBRARIES "${new_interface}")
  endforeach()
  list(APPEND dependencies ${ARG_DEPENDENCIES})
  list(REMOVE_DUPLICATES dependencies)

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
  foreach(dep IN LISTS dependencies)
    string(APPEND SKDI_PACKAGE_DEPENDENCIES "find_dependency(${dep})\n")
  endforeach()
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/PackageConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}Config.cmake INSTALL_DESTINATION ${cmake_dir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}ConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}Config.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}ConfigVersion.cmake DESTINATION ${cmake_dir})
endfunction()
