# A standalone project built against an *installed* libhfm (tests/install builds and runs it):
#   cmake -S examples/find_package_hfm -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example && build-example/hfm_example examples/aircraft/sea_king_mk50.toml
cmake_minimum_required(VERSION 3.25)
project(hfm_find_package_example LANGUAGES CXX)

find_package(hfm 0.1 REQUIRED)  # also finds skdi_common (common::common) and Eigen

add_executable(hfm_example main.cc)
target_link_libraries(hfm_example PRIVATE hfm::hfm)

# With -DSKDI_CHECK_INSTALLED_HEADERS=ON (tests/install sets it) every installed header of
# the package is compiled on its own, so a header missing from the install or not
# self-contained fails the build; and a header may include (with "") only headers of the
# folders given, so one that needs a library the package does not depend on fails too.
option(SKDI_CHECK_INSTALLED_HEADERS "Compile every installed header of the package on its own" OFF)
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
if(SKDI_CHECK_INSTALLED_HEADERS)
  check_installed_headers(common common::common common)
  check_installed_headers(hfm hfm::hfm hfm common)
endif()
