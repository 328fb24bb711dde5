# The installed-header check of the install tests (tests/install), included by the
# examples/find_package_* projects when the test configures them with
# -DSKDI_HEADER_CHECK_MODULE=<this file>: every installed header of the package is compiled on
# its own, so a header missing from the install or not self-contained fails the build; and a
# header may include (with "") only headers of the folders given, so one that needs a library
# the package does not depend on fails too.
# check_installed_headers(<folder under include/> <target> <allowed include folders...>)
function(check_installed_headers folder target)
  get_target_property(include_dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  set(sources "")
  foreach(dir IN LISTS include_dirs)
    file(GLOB_RECURSE headers RELATIVE ${dir} ${dir}/${folder}/*.h)
    foreach(header IN LISTS headers)
      file(STRINGS ${dir}/${header} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
      foreach(line IN LISTS includes)
        string(REGEX REPLACE "^[^\"]*\"([^\"/]*)/?.*$" "\\1" root "${line}")
        if(NOT root IN_LIST ARGN)
          list(JOIN ARGN "/, " allowed)
          message(SEND_ERROR "${header}: '${line}' includes from '${root}/'; the headers under "
                             "${folder}/ may include only from ${allowed}/")
        endif()
      endforeach()
      string(MAKE_C_IDENTIFIER ${header} id)
      set(source ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cc)
      file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"  // must compile alone\n")
      list(APPEND sources ${source})
    endforeach()
  endforeach()
  list(LENGTH sources num_headers)
  if(num_headers EQUAL 0)
    message(FATAL_ERROR "no headers found under '${include_dirs}' / ${folder}")
  endif()
  message(STATUS "checking ${num_headers} installed headers under ${folder}/")
  add_library(header_check_${folder} OBJECT ${sources})
  target_link_libraries(header_check_${folder} PRIVATE ${target})
endfunction()
