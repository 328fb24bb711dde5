# End-to-end checks of the command-line programs (exit codes and messages).
set(aircraft ${PROJECT_SOURCE_DIR}/examples/aircraft/sea_king_mk50.toml)
add_test(NAME "apps: hfm --help lists the commands" COMMAND hfm_cli --help)
set_tests_properties("apps: hfm --help lists the commands" PROPERTIES
  PASS_REGULAR_EXPRESSION "trim.*sweep.*fly")
add_test(NAME "apps: hfm fly --help documents the options" COMMAND hfm_cli fly --help)
set_tests_properties("apps: hfm fly --help documents the options" PROPERTIES
  PASS_REGULAR_EXPRESSION "--speed-mps.*--out")
# A misspelt option is refused (exit code 2) with a suggestion.
add_test(NAME "apps: hfm trim refuses a misspelt option"
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:hfm_cli>
  "-DARGS=trim|--aircraft|${aircraft}|--sped-mps|10" -DEXPECT_CODE=2 -DEXPECT_TEXT=speed-mps
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
# A missing aircraft file is refused (exit code 2) naming the file.
add_test(NAME "apps: hfm trim names a missing aircraft file"
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:hfm_cli>
  "-DARGS=trim|--aircraft|/nonexistent/heli.toml" -DEXPECT_CODE=2 -DEXPECT_TEXT=/nonexistent/heli.toml
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
# A short flight end to end: CSV written with the named columns.
add_test(NAME "apps: hfm fly writes its time histories"
  COMMAND hfm_cli fly --aircraft ${aircraft} --speed-mps 10 --duration-s 0.5 --azimuth-step-deg 5
          --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/fly_smoke)
set_tests_properties("apps: hfm fly writes its time histories" PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote .*fly_smoke.csv \\(125 samples\\)")
# Linearise, then design an LQR gain for the written model file (two programs, one file).
add_test(NAME "apps: hfm linearize writes a model that hfm lqr reads"
  COMMAND ${CMAKE_COMMAND} -DHFM=$<TARGET_FILE:hfm_cli> -DAIRCRAFT=${aircraft}
  -DOUT=${CMAKE_CURRENT_BINARY_DIR}/sea_king_10mps.json
  -DWEIGHTS=${PROJECT_SOURCE_DIR}/examples/autopilot/sea_king_lqr_pi.toml
  -P ${CMAKE_CURRENT_SOURCE_DIR}/linearize_then_lqr.cmake)
# The autopilot flies the seed's 10 m descent and completes it within 8 s.
add_test(NAME "apps: hfm fly --trajectory descent completes within 8 s"
  COMMAND hfm_cli fly --aircraft ${aircraft} --trajectory descent --no-plots
          --out ${CMAKE_CURRENT_BINARY_DIR}/descent)
set_tests_properties("apps: hfm fly --trajectory descent completes within 8 s" PROPERTIES
  PASS_REGULAR_EXPRESSION "completion time: [0-7]\\.[0-9]+ s .*: desired")
