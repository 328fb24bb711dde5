# hmb: the MPI flow solver program (mpirun -np N hmb case.toml) and its benchmark.
# The program links the hmb library, which brings libhfm's headers (hfm/core/hmb_nondim.h,
# the one implementation of the seed's Table 2 non-dimensionalisation; hfm/io/config_file.h).
if(TARGET hmb)
  add_executable(hmb_app hmb_main.cc case_file.cc outputs.cc)
  set_target_properties(hmb_app PROPERTIES OUTPUT_NAME hmb)
  target_link_libraries(hmb_app PRIVATE hmb skdi_warnings)
  # With coupling_proto the program also serves the coupling protocol ([coupling] section).
  if(TARGET coupling)
    target_sources(hmb_app PRIVATE coupling_server.cc)
    target_link_libraries(hmb_app PRIVATE coupling)
    target_compile_definitions(hmb_app PRIVATE HMB_WITH_COUPLING=1)
  endif()
  add_executable(hmb_bench hmb_bench.cc)
  target_link_libraries(hmb_bench PRIVATE hmb skdi_warnings)
endif()
