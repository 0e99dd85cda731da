# The same scenario in-process and with --onboard-process: both pass (mapped_fraction read
# from adit-onboard's map.bt in the second) with the same state_hash.
#   -DADIT=adit -DSCENARIO=file.lua -DOUT=dir
foreach(mode in process)
  set(flags "")
  if(mode STREQUAL "process")
    set(flags --onboard-process)
  endif()
  execute_process(COMMAND "${ADIT}" run "${SCENARIO}" --quiet --out "${OUT}/${mode}" ${flags}
                  RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 900)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${mode}: exit ${rc}\n${err}")
  endif()
  file(READ "${OUT}/${mode}/report.json" report)
  string(JSON hash_${mode} GET "${report}" state_hash)
endforeach()
if(NOT hash_in STREQUAL hash_process)
  message(FATAL_ERROR "state_hash ${hash_in} in-process, ${hash_process} through adit-onboard")
endif()
