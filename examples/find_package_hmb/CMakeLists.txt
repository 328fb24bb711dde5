# A standalone project built against an *installed* hmb (tests/install builds and runs it):
#   cmake -S examples/find_package_hmb -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example && mpiexec -n 1 build-example/hmb_example
cmake_minimum_required(VERSION 3.25)
project(hmb_find_package_example LANGUAGES CXX)

find_package(hmb 0.1 REQUIRED)  # also finds skdi_common, MPI (C++) and Eigen

add_executable(hmb_example main.cc)
target_link_libraries(hmb_example PRIVATE hmb::hmb)

# The install test (tests/install) also compiles every installed header on its own.
if(SKDI_HEADER_CHECK_MODULE)
  include(${SKDI_HEADER_CHECK_MODULE})
  check_installed_headers(hmb hmb::hmb hmb common)  # hmb does not depend on hfm
endif()
