add_executable(bench_hover bench_hover.cpp)
target_link_libraries(bench_hover PRIVATE adit_sim adit_warnings)
target_compile_definitions(bench_hover PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE adit_sim PkgConfig::LIBAV adit_warnings)
target_compile_definitions(bench_render PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_mission bench_mission.cpp)
target_link_libraries(bench_mission PRIVATE adit_sim adit_warnings)
target_compile_definitions(bench_mission PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The hover wind test calibration (docs/validation.md); its --check is the test calibration.hover_table.
add_executable(calibrate_hover calibrate_hover.cpp)
target_link_libraries(calibrate_hover PRIVATE adit_sim adit_warnings)
target_compile_definitions(calibrate_hover PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_mapping bench_mapping.cpp)
target_link_libraries(bench_mapping PRIVATE adit_sim adit_warnings)
target_compile_definitions(bench_mapping PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Runs the adit binary itself, as a user's sweep does.
add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE adit_engine nlohmann_json::nlohmann_json adit_warnings)
target_compile_definitions(bench_sweep PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ADIT_EXE="$<TARGET_FILE:adit>")
add_dependencies(bench_sweep adit)
