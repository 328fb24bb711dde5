# The tree's layering (README "Architecture"), checked on the sources' #include lines.
add_test(NAME "architecture: common <- {hfm, hmb} <- coupling <- apps, no hmb -> hfm arrow"
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
