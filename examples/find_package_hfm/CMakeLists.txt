# A standalone project built against an *installed* libhfm (tests/install builds and runs it):
#   cmake -S examples/find_package_hfm -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example && build-example/hfm_example examples/aircraft/sea_king_mk50.toml
cmake_minimum_required(VERSION 3.25)
project(hfm_find_package_example LANGUAGES CXX)

find_package(hfm 0.1 REQUIRED)  # also finds skdi_common (common::common) and Eigen

add_executable(hfm_example main.cc)
target_link_libraries(hfm_example PRIVATE hfm::hfm)

# The install test (tests/install) also compiles every installed header on its own.
if(SKDI_HEADER_CHECK_MODULE)
  include(${SKDI_HEADER_CHECK_MODULE})
  check_installed_headers(common common::common common)
  check_installed_headers(hfm hfm::hfm hfm common)
endif()
