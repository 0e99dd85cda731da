# The pinned state_hash of one shipped scenario at seed 1 (tests/pinned/state_hashes.txt):
# `adit run FILE --seed 1` must exit with the code the table gives and end in the state
# whose hash it gives. A change of behaviour shows here; the commit that makes it updates
# the row and says why (as Box2D pins its determinism hash).
#   -DADIT=adit -DSOURCE_DIR=repo -DFILE=scenarios/x.lua -DEXIT=0 -DHASH=0123... -DOUT=dir
#   [-DFLAGS=--onboard-process]: the same run with the onboard stack in its own process
execute_process(COMMAND "${ADIT}" run "${SOURCE_DIR}/${FILE}" --seed 1 --quiet --out "${OUT}" ${FLAGS}
                RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 1500)
if(NOT EXISTS "${OUT}/report.json")
  message(FATAL_ERROR "${FILE}: no report.json (exit ${rc})\n${err}")
endif()
file(READ "${OUT}/report.json" report)
string(JSON hash GET "${report}" state_hash)
set(problems "")
if(NOT rc STREQUAL "${EXIT}")
  string(APPEND problems "\n  exit ${rc}, pinned ${EXIT}")
endif()
if(NOT hash STREQUAL "${HASH}")
  string(APPEND problems "\n  state_hash ${hash}, pinned ${HASH}")
endif()
if(problems)
  message(FATAL_ERROR "${FILE} at seed 1 is not the run tests/pinned/state_hashes.txt pins:${problems}\n"
                      "If the change of behaviour is intended, update its row and say why in the commit.\n${err}")
endif()
if(DEFINED SAME_MAP)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${SAME_MAP}" "${OUT}/map.bt" RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "${FILE}: ${OUT}/map.bt is not the bytes of ${SAME_MAP}")
  endif()
endif()
