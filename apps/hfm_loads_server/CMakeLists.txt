# hfm_loads_server: the surrogate loads server of the coupling bridge (issue 4). Answers the
# coupling.v1 protocol by evaluating libhfm's own aerodynamic model; MPI-launchable (rank 0
# talks), built without MPI when none is found.
if(TARGET coupling)
  add_executable(hfm_loads_server main.cc)
  target_link_libraries(hfm_loads_server PRIVATE coupling hfm app_cli skdi_warnings)
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    target_link_libraries(hfm_loads_server PRIVATE MPI::MPI_CXX)
    target_compile_definitions(hfm_loads_server PRIVATE HFM_LOADS_SERVER_MPI=1)
  endif()
endif()
