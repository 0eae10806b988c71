# The docs test (cmake -P): runs doxygen with WARN_IF_UNDOCUMENTED=YES over the public headers
# and fails when it reports anything, listing every warning (an undocumented function, struct
# field, macro or type, or a documentation error such as an unknown command or @param name).
# Arguments: DOXYGEN DOXYFILE OUT LOG.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${DOXYGEN} ${DOXYFILE} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "doxygen failed (${rc}):\n${out}\n${err}")
endif()
set(warnings "")
if(EXISTS ${LOG})
  file(STRINGS ${LOG} lines)
  foreach(l IN LISTS lines)
    if(l MATCHES "warning:|error:")
      list(APPEND warnings "${l}")
    elseif(l MATCHES "^  parameter" AND warnings)
      # the continuation of "The following parameters of ... are not documented:"
      list(POP_BACK warnings last)
      list(APPEND warnings "${last} ${l}")
    endif()
  endforeach()
endif()
list(LENGTH warnings n)
if(n GREATER 0)
  string(REPLACE ";" "\n" listing "${warnings}")
  message("${listing}")
  message(FATAL_ERROR "${n} doxygen warning(s) in the public headers, listed above: document "
                      "every public function, struct field, macro and type (units, frames, "
                      "ownership, errors) in its header")
endif()
message(STATUS "API reference complete: 0 doxygen warnings")
