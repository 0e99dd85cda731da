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
  src/proposal.cpp
  src/script.cpp
)
target_include_directories(adit_scripting PUBLIC include)
target_link_libraries(adit_scripting PUBLIC adit_engine PRIVATE lua54 adit_warnings)
target_compile_definitions(adit_scripting PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Lua prelude is scripting/src/prelude.lua, embedded at build time.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/prelude.lua.inc
                   COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/prelude.lua
                           -DOUT=${CMAKE_CURRENT_BINARY_DIR}/prelude.lua.inc -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_lua.cmake
                   DEPENDS src/prelude.lua embed_lua.cmake
                   COMMENT "Embedding the Lua prelude")
target_sources(adit_scripting PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/prelude.lua.inc)
target_include_directories(adit_scripting PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
