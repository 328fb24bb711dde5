# Install test: installs this build into a fresh prefix under the build tree, then configures,
# builds (including a compile of every installed header on its own) and runs
# examples/find_package_example against that prefix with find_package(hfm 0.1). Any failing
# step fails the test; nothing is worked around, so a broken package export shows here.
# The install step installs everything this build installs, so run it after a full build
# (as CTest normally is).
set(hfm_install_test_dir ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME "install: find_package(hfm) example builds and runs against the installed package"
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONFIG=$<CONFIG>
    -DWORK_DIR=${hfm_install_test_dir}
    -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/find_package_example
    -DAIRCRAFT=${PROJECT_SOURCE_DIR}/examples/aircraft/sea_king_mk50.toml
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DEIGEN_DIR=${Eigen3_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(
  "install: find_package(hfm) example builds and runs against the installed package"
  PROPERTIES TIMEOUT 900 LABELS install RUN_SERIAL TRUE)
