# Runs a fuzzer for a bounded time over a fresh copy of the seed corpus (the project's
# scenarios, examples and golden bad inputs; none with -DNO_SEEDS=ON). Fails on any crash, leak,
# timeout or out-of-memory the fuzzer reports.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/corpus")
if(NOT NO_SEEDS)  # -DNO_SEEDS=ON: from an empty corpus
  file(GLOB seeds "${SOURCE_DIR}/scenarios/*.lua" "${SOURCE_DIR}/scenarios/examples/*.lua"
       "${SOURCE_DIR}/scenarios/experiments/*.lua" "${SOURCE_DIR}/tests/golden/*.lua" "${SOURCE_DIR}/tests/e2e/*.lua")
  file(COPY ${seeds} DESTINATION "${WORK}/corpus")
endif()
execute_process(COMMAND "${FUZZER}" -max_total_time=${SECONDS} -timeout=20 -rss_limit_mb=4096 -print_final_stats=1
                        "-artifact_prefix=${WORK}/" "${WORK}/corpus"
                WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${err}")
message(STATUS "fuzz: ${runs}")
if(NOT rc EQUAL 0)
  file(GLOB crashes "${WORK}/crash-*" "${WORK}/leak-*" "${WORK}/timeout-*" "${WORK}/oom-*")
  message(FATAL_ERROR "the fuzzer failed (exit ${rc}); inputs: ${crashes}\n${err}")
endif()
