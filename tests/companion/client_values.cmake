# What the companion-client tests share: run the scenario (it must pass), then read each
# named value the client recorded (report.json companion.values) into a variable of its name.
#   adit_client_values(name...)   with -DADIT=adit -DSCENARIO=file.lua -DOUT=dir
macro(adit_client_values)
  execute_process(COMMAND "${ADIT}" run "${SCENARIO}" --quiet --out "${OUT}" RESULT_VARIABLE rc ERROR_VARIABLE err
                  TIMEOUT 600)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "exit ${rc}\n${err}")
  endif()
  file(READ "${OUT}/report.json" report)
  foreach(name ${ARGN})
    string(JSON ${name} GET "${report}" companion values ${name})
  endforeach()
endmacro()
