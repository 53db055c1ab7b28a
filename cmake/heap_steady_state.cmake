# cmake -D VALGRIND=... -D PROGRAM=... -P heap_steady_state.cmake
# Runs PROGRAM under valgrind with 10 and with 1000 control ticks and fails unless both report
# the same number of heap allocations: the steady state of the C API allocates nothing.
foreach(ticks 10 1000)
  execute_process(COMMAND ${VALGRIND} --error-exitcode=1 --leak-check=full ${PROGRAM} ${ticks}
                  RESULT_VARIABLE rc ERROR_VARIABLE log OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "valgrind run with ${ticks} ticks failed (${rc}):\n${log}")
  endif()
  string(REGEX MATCH "total heap usage: ([0-9,]+) allocs" _ "${log}")
  set(allocs_${ticks} "${CMAKE_MATCH_1}")
  message(STATUS "${ticks} ticks: ${CMAKE_MATCH_1} allocations")
endforeach()
if(allocs_10 STREQUAL "" OR NOT allocs_10 STREQUAL allocs_1000)
  message(FATAL_ERROR "heap allocations grow with the ticks: ${allocs_10} (10) vs ${allocs_1000} (1000)")
endif()
