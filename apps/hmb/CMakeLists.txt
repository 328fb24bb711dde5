# hmb: the MPI flow solver program (mpirun -np N hmb case.toml) and its benchmark. The program
# is argument handling only: the case file, the run and the outputs are hmb::run (the hmb
# library, which links common and MPI, not hfm); with coupling_proto it also serves the
# coupling protocol ([coupling] section) through the hmb_coupling library.
if(TARGET hmb)
  add_executable(hmb_app hmb_main.cc)
  set_target_properties(hmb_app PROPERTIES OUTPUT_NAME hmb)
  target_link_libraries(hmb_app PRIVATE hmb app_cli skdi_warnings)
  if(TARGET hmb_coupling)
    target_link_libraries(hmb_app PRIVATE hmb_coupling)
    target_compile_definitions(hmb_app PRIVATE HMB_WITH_COUPLING=1)
  endif()
  add_executable(hmb_bench hmb_bench.cc)
  target_link_libraries(hmb_bench PRIVATE hmb app_cli skdi_warnings)
endif()
