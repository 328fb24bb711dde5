# Galilean invariance of the ALE solver with moving no-slip walls: the loads on a cylinder
# in a uniform free stream on a fixed grid equal those of the same grid translating through
# still air (earth-fixed frame, seed Section 2.4).
# Variables: MPIEXEC, HMB, CSV_CHECK, SRC (cases folder), WORK, REL_TOL.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
foreach(v fixed moving)
  set(OUT_DIR ${WORK}/${v})
  configure_file(${SRC}/galilean_${v}.toml.in ${WORK}/${v}.toml @ONLY)
  execute_process(COMMAND ${MPIEXEC} -np 1 --oversubscribe ${HMB} ${WORK}/${v}.toml
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${v}:\n${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "hmb ${v} failed (${rc}):\n${out}\n${err}")
  endif()
endforeach()
execute_process(COMMAND ${CSV_CHECK} compare ${WORK}/fixed/cyl_loads.csv ${WORK}/moving/cyl_loads.csv
                        ${REL_TOL} 1e-9 cylinder_force_nd_x cylinder_force_nd_y
                        cylinder_viscous_force_nd_x cylinder_moment_nd_z
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the loads differ between the fixed and the translating grid")
endif()
# The dimensional columns of the [reference] run: force_n = force_nd * rho V^2 L^2.
execute_process(COMMAND ${CSV_CHECK} grep ${WORK}/moving/cyl_loads.csv "the grid moves rigidly in G"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${out}${err}")
endif()
