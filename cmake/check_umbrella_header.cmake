# Fails when a public C++ header of the core is not included by toonamp/toonamp.h, which promises
# the whole C++ API in one include. Not expected there: the C API (toonamp_c.h), the export
# macros and the generated version macros (both reached through the others).
# Usage: cmake -DINCLUDE_DIR=plugin/include -P check_umbrella_header.cmake
get_filename_component(INCLUDE_DIR "${INCLUDE_DIR}" ABSOLUTE)
file(READ ${INCLUDE_DIR}/toonamp/toonamp.h umbrella)
file(GLOB_RECURSE headers RELATIVE ${INCLUDE_DIR} ${INCLUDE_DIR}/toonamp/*.h)
set(missing "")
foreach(h IN LISTS headers)
  if(h MATCHES "^toonamp/(toonamp|toonamp_c|export|version_config)\\.h$")
    continue()
  endif()
  string(FIND "${umbrella}" "#include \"${h}\"" at)
  if(at LESS 0)
    string(APPEND missing "  ${h}\n")
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "toonamp/toonamp.h does not include these public headers:\n${missing}")
endif()
list(LENGTH headers n)
message(STATUS "toonamp/toonamp.h includes all ${n} public headers but the C API's and the macros'")
