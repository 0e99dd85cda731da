# adit sweep over sweep_clients.lua: all runs recorded, some in error (the crashing client),
# some passing.   -DADIT=adit -DSCENARIO=sweep_clients.lua -DOUT=dir
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${ADIT}" sweep "${SCENARIO}" --runs 8 --jobs 2 --out "${OUT}" --no-plots
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 600)
file(STRINGS "${OUT}/runs.jsonl" lines)
list(LENGTH lines n)
set(errors 0)
set(passes 0)
foreach(l ${lines})
  string(JSON v GET "${l}" status)
  if(v STREQUAL "error")
    math(EXPR errors "${errors} + 1")
  elseif(v STREQUAL "pass")
    math(EXPR passes "${passes} + 1")
  endif()
endforeach()
if(NOT n EQUAL 8 OR errors EQUAL 0 OR passes EQUAL 0)
  message(FATAL_ERROR "sweep with crashing clients: ${n} runs recorded, ${errors} errors, ${passes} passes "
                      "(expected 8, some of each; exit ${rc})\n${out}\n${err}")
endif()
message(STATUS "sweep with crashing clients: ${errors} errors, ${passes} passes of ${n}")
