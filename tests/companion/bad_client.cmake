# A misbehaving client (bad_client.py MODE) ends the run: exit 3 (verdict error), report.json
# written with verdict "error" and an end_reason containing REASON.
#   -DADIT=adit -DSCENARIO=bad_client.lua -DMODE=hang -DREASON=text -DOUT=dir
string(TIMESTAMP t0 "%s")
execute_process(COMMAND "${ADIT}" run "${SCENARIO}" --set mode=${MODE} --quiet --out "${OUT}"
                RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 100)
string(TIMESTAMP t1 "%s")
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "${MODE}: exit ${rc}, expected 3 (verdict error)\n${err}")
endif()
file(READ "${OUT}/report.json" report)
string(JSON verdict GET "${report}" verdict)
string(JSON reason GET "${report}" end_reason)
if(NOT verdict STREQUAL "error")
  message(FATAL_ERROR "${MODE}: verdict ${verdict}, expected error")
endif()
string(FIND "${reason}" "${REASON}" at)
if(at LESS 0)
  message(FATAL_ERROR "${MODE}: end_reason '${reason}' does not say '${REASON}'")
endif()
math(EXPR took "${t1} - ${t0}")
if(took GREATER 30)
  message(FATAL_ERROR "${MODE}: the run took ${took} s to end")
endif()
