# The hfm command-line program: trim, sweep, fly, linearize, lqr (CLI11 through apps/cli).
add_executable(hfm_cli main.cc fly_command.cc trim_commands.cc autopilot_commands.cc progress.cc)
set_target_properties(hfm_cli PROPERTIES OUTPUT_NAME hfm)
target_link_libraries(hfm_cli PRIVATE app_cli hfm skdi_warnings)
install(TARGETS hfm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
