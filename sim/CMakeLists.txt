# The run harness: a Simulation built from a ScenarioDef (the loop's named stages), the
# mission executor, the ground-truth monitors and the report. It wires the engine, the
# onboard stack and the scenario's script together; the commands (cli/) and the benchmarks
# (bench/) link it, and it knows nothing of either.
add_library(adit_sim STATIC
  src/companion.cpp
  src/process_companion.cpp
  src/mission.cpp
  src/mission_check.cpp
  src/motion_profile.cpp
  src/monitors.cpp
  src/face_coverage.cpp
  src/mapped_fraction.cpp
  src/simulation.cpp
  src/report.cpp
  src/durable.cpp
)
target_include_directories(adit_sim PUBLIC include)
# nlohmann_json is public: sim/report.hpp's RunReport converts to and from its json.
target_link_libraries(adit_sim PUBLIC adit_scripting adit_render adit_engine adit_autonomy adit_protocol nlohmann_json::nlohmann_json
                               PRIVATE octomap adit_warnings)
