# The commands (run, check, matrix, sweep, merge), their worker processes, statistics and
# plots, over the run harness in sim/. A library so the end-to-end tests can drive it.
add_library(adit_cli STATIC
  src/commands.cpp
  src/flags.cpp
  src/matrix.cpp
  src/sweep.cpp
  src/sweep_ce.cpp
  src/cross_entropy.cpp
  src/local_search.cpp
  src/sweep_record.cpp
  src/sweep_summary.cpp
  src/stats.cpp
  src/workers.cpp
  src/plot.cpp
)
target_include_directories(adit_cli PUBLIC include)
target_link_libraries(adit_cli PUBLIC adit_sim
                               PRIVATE nlohmann_json::nlohmann_json adit_warnings)
target_compile_definitions(adit_cli PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ADIT_VERSION="${PROJECT_VERSION}"
                                           ADIT_BUILD_TYPE="$<IF:$<CONFIG:>,default,$<CONFIG>>")

add_executable(adit src/main.cpp)
target_link_libraries(adit PRIVATE adit_cli adit_warnings)
set_target_properties(adit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(TARGET adit_bag)  # adit run --bag, where librosbag is
  target_link_libraries(adit_cli PRIVATE adit_bag)
endif()
