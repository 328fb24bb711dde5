# cmake -P script run by the install tests (tests/install/CMakeLists.txt). Two modes:
#  MODE=install: a fresh prefix WORK_DIR/prefix, then cmake --install BUILD_DIR into it (the
#    fixture every example test needs).
#  MODE=example: checks that the files EXPECT_FILES (paths under the prefix) are installed,
#    configures examples/find_package_<PACKAGE> (EXAMPLE_DIR) against the prefix with every
#    installed header of the package compiled on its own (SKDI_HEADER_CHECK_MODULE), checks
#    that the project's packages came from the prefix, builds it and runs RUN_COMMAND (in
#    which @EXAMPLE@ stands for the built EXAMPLE_TARGET); its output must match
#    EXPECT_OUTPUT (a regex). List arguments (EXPECT_FILES, RUN_COMMAND) are '|'-separated.
# Stops at the first failing step with its output; nothing is worked around, so a broken
# package export shows here.
cmake_minimum_required(VERSION 3.25)  # policies (IN_LIST)
foreach(var MODE BUILD_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_install_test.cmake: ${var} is not set")
  endif()
endforeach()
set(prefix ${WORK_DIR}/prefix)

function(run_step name)
  message(STATUS "[install test] ${name}: ${ARGN}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[install test] step '${name}' failed (exit ${rc})")
  endif()
  set(step_output "${out}${err}" PARENT_SCOPE)
endfunction()

if(MODE STREQUAL "install")
  file(REMOVE_RECURSE ${WORK_DIR})
  file(MAKE_DIRECTORY ${WORK_DIR})
  set(config_args "")
  if(DEFINED CONFIG AND NOT CONFIG STREQUAL "")
    set(config_args --config ${CONFIG})
  endif()
  run_step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} ${config_args})
  message(STATUS "[install test] installed into ${prefix}")
  return()
elseif(NOT MODE STREQUAL "example")
  message(FATAL_ERROR "run_install_test.cmake: MODE is '${MODE}'; expected install or example")
endif()

foreach(var PACKAGE EXAMPLE_DIR EXAMPLE_TARGET RUN_COMMAND EXPECT_OUTPUT GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_install_test.cmake: ${var} is not set")
  endif()
endforeach()
if(NOT EXISTS ${prefix}/lib/cmake/${PACKAGE} AND NOT EXISTS ${prefix}/lib64/cmake/${PACKAGE})
  message(FATAL_ERROR "[install test] no package ${PACKAGE} under ${prefix}/lib*/cmake (did "
                      "the install fixture run?)")
endif()
string(REPLACE "|" ";" expect_files "${EXPECT_FILES}")
foreach(file IN LISTS expect_files)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "[install test] ${prefix}/${file} is not installed")
  endif()
endforeach()

set(example_build ${WORK_DIR}/${PACKAGE}-example-build)
file(REMOVE_RECURSE ${example_build})
# The build's compiler launcher (ccache) if any: a rerun then recompiles only what changed.
set(launcher_arg "")
if(DEFINED CXX_COMPILER_LAUNCHER AND NOT CXX_COMPILER_LAUNCHER STREQUAL "")
  set(launcher_arg -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_COMPILER_LAUNCHER})
endif()
set(eigen_arg "")
if(DEFINED EIGEN_DIR AND NOT EIGEN_DIR STREQUAL "")
  set(eigen_arg -DEigen3_DIR=${EIGEN_DIR})
endif()
run_step("configure example" ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${example_build}
  -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release
  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF ${eigen_arg} ${launcher_arg}
  -DSKDI_HEADER_CHECK_MODULE=${CMAKE_CURRENT_LIST_DIR}/check_installed_headers.cmake)
# The project's packages (the one asked for and those it finds) must come from the fresh
# prefix, not from a copy installed elsewhere.
file(STRINGS ${example_build}/CMakeCache.txt package_dirs
  REGEX "^(skdi_common|hfm|hmb|coupling)_DIR:")
set(found_packages "")
foreach(line IN LISTS package_dirs)
  string(REGEX MATCH "^([a-z_]+)_DIR:[A-Z]+=(.*)$" _ "${line}")
  list(APPEND found_packages ${CMAKE_MATCH_1})
  string(FIND "${CMAKE_MATCH_2}/" "${prefix}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "[install test] find_package(${CMAKE_MATCH_1}) used '${CMAKE_MATCH_2}', "
                        "expected a directory under ${prefix}")
  endif()
endforeach()
if(NOT PACKAGE IN_LIST found_packages)
  message(FATAL_ERROR "[install test] ${PACKAGE}_DIR is not in the example's CMake cache")
endif()
run_step("build example" ${CMAKE_COMMAND} --build ${example_build} --parallel 2)
string(REPLACE "|" ";" run_command "${RUN_COMMAND}")
string(REPLACE "@EXAMPLE@" "${example_build}/${EXAMPLE_TARGET}" run_command "${run_command}")
run_step("run example" ${run_command})
if(NOT step_output MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "[install test] the example's output does not match '${EXPECT_OUTPUT}'")
endif()
message(STATUS "[install test] find_package(${PACKAGE}) passed")
