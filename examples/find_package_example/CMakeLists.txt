# A standalone project built against an *installed* libhfm (tests/install builds and runs it):
#   cmake -S examples/find_package_example -B build-example -DCMAKE_PREFIX_PATH=<hfm prefix>
#   cmake --build build-example && build-example/hfm_example examples/aircraft/sea_king_mk50.toml
# With -DHFM_EXAMPLE_CHECK_HEADERS=ON every installed header is also compiled on its own, so a
# header that is missing from the install or not self-contained fails the build.
cmake_minimum_required(VERSION 3.25)
project(hfm_find_package_example LANGUAGES CXX)

find_package(hfm 0.1 REQUIRED)

add_executable(hfm_example main.cc)
target_link_libraries(hfm_example PRIVATE hfm::hfm)

option(HFM_EXAMPLE_CHECK_HEADERS "Compile every installed hfm header on its own" OFF)
if(HFM_EXAMPLE_CHECK_HEADERS)
  get_target_property(hfm_include_dirs hfm::hfm INTERFACE_INCLUDE_DIRECTORIES)
  set(header_sources "")
  foreach(dir IN LISTS hfm_include_dirs)
    file(GLOB_RECURSE headers RELATIVE ${dir} ${dir}/hfm/*.h)
    foreach(header IN LISTS headers)
      string(MAKE_C_IDENTIFIER ${header} id)
      set(source ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cc)
      file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"  // must compile alone\n")
      list(APPEND header_sources ${source})
    endforeach()
  endforeach()
  list(LENGTH header_sources num_headers)
  if(num_headers EQUAL 0)
    message(FATAL_ERROR "no hfm headers found under '${hfm_include_dirs}'")
  endif()
  message(STATUS "checking ${num_headers} installed hfm headers")
  add_library(hfm_header_check OBJECT ${header_sources})
  target_link_libraries(hfm_header_check PRIVATE hfm::hfm)
endif()
