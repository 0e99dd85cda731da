add_library(adit_scripting STATIC
  src/lua_state.cpp
  src/table_reader.cpp
  src/scenario_loader.cpp
  src/load_helpers.cpp
  src/wrap_scenario.cpp
  src/wrap_world.cpp
  src/wrap_onboard.cpp
  src/wrap_mission.cpp
  src/wrap_expect.cpp
  src/wrap_matrix.cpp
  src/wrap_modules.cpp
  src/distributions.cpp
  src/script.cpp
)
target_include_directories(adit_scripting PUBLIC include)
target_link_libraries(adit_scripting PUBLIC adit_engine PRIVATE lua54 adit_warnings)
target_compile_definitions(adit_scripting PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
