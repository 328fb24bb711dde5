# cmake -P script run by CTest: the layering of the tree (README "Architecture"),
#   common  <-  {hfm, hmb}  <-  coupling_proto  <-  apps
# checked on the #include lines of every source file: a folder may include only its own
# headers, those of the layers below it, and third-party headers. Fails listing every
# offending line (file:line: #include ...).
if(NOT DEFINED SOURCE_DIR)
  message(FATAL_ERROR "check_layers.cmake: SOURCE_DIR is not set")
endif()

# folder -> the project folders it must not include from
set(forbidden_common "hfm/;hmb/;coupling/;apps/")
set(forbidden_hfm "hmb/;coupling/;apps/")
set(forbidden_hmb "hfm/;coupling/;apps/")
set(forbidden_coupling_proto "apps/")

set(violations "")
foreach(layer common hfm hmb coupling_proto)
  file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR}
    ${SOURCE_DIR}/${layer}/*.h ${SOURCE_DIR}/${layer}/*.cc)
  if(NOT sources)
    message(FATAL_ERROR "check_layers.cmake: no sources under ${SOURCE_DIR}/${layer}")
  endif()
  foreach(source IN LISTS sources)
    file(STRINGS ${SOURCE_DIR}/${source} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*" "\\1" header "${line}")
      foreach(prefix IN LISTS forbidden_${layer})
        string(FIND "${header}" "${prefix}" at)
        if(at EQUAL 0)
          list(APPEND violations "${source}: #include \"${header}\" (${layer} must not depend on ${prefix})")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()

if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "layering violations:\n  ${text}")
endif()
message(STATUS "layering: common <- {hfm, hmb} <- coupling_proto <- apps holds")
