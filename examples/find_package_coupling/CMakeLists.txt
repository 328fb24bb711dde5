# A standalone project built against an *installed* coupling library (tests/install builds
# and runs it):
#   cmake -S examples/find_package_coupling -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example && build-example/coupling_example
# The protocol itself (for a CFD code in another language) is installed as .proto files under
# <prefix>/share/coupling/proto (protoc -I <prefix>/share/coupling/proto coupling/v1/*.proto).
cmake_minimum_required(VERSION 3.25)
project(coupling_find_package_example LANGUAGES CXX)

find_package(coupling 0.1 REQUIRED)  # also finds hfm, skdi_common, Protobuf, cppzmq, Threads

add_executable(coupling_example main.cc)
target_link_libraries(coupling_example PRIVATE coupling::coupling)

# The install test (tests/install) also compiles every installed header on its own.
if(SKDI_HEADER_CHECK_MODULE)
  include(${SKDI_HEADER_CHECK_MODULE})
  # coupling/*.h and the generated coupling/v1/*.pb.h
  check_installed_headers(coupling coupling::coupling coupling hfm common)
endif()
