find_package(GTest REQUIRED)
include(GoogleTest)

# TIMEOUT (default 600 s) and COST (ctest starts the costliest first) for each test.
function(adit_test name)
  cmake_parse_arguments(T "" "TIMEOUT;COST" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main adit_warnings)
  target_compile_definitions(${name} PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             ADIT_BINARY="$<TARGET_FILE:adit>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT} COST ${T_COST}
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endfunction()

# The autonomy's tests link the autonomy alone: they cannot peek at the world.
adit_test(autonomy_tests
  SOURCES autonomy/flight_controller_test.cpp autonomy/estimator_test.cpp autonomy/mapper_test.cpp
          autonomy/map_checker_test.cpp autonomy/rrt_planner_test.cpp autonomy/people_tracker_test.cpp
          autonomy/path_follower_test.cpp autonomy/inspection_planner_test.cpp
          autonomy/geometry_test.cpp autonomy/seed_tree_test.cpp autonomy/def_validation_test.cpp
          autonomy/land_detector_test.cpp autonomy/map_align_test.cpp
  LIBS adit_autonomy octomap)

# The companion protocol links the autonomy's interface and protobuf, not the world.
adit_test(protocol_tests SOURCES protocol/protocol_test.cpp LIBS adit_protocol adit_autonomy)

# ROS 1 (when Debian's packages are installed): the mavros_msgs definitions adit carries.
if(ADIT_ROS)
  adit_test(ros_tests SOURCES ros/msgs_test.cpp ros/px4_modes_test.cpp ros/setpoints_test.cpp ros/sensor_messages_test.cpp
                            ros/options_test.cpp ros/from_ros_test.cpp LIBS adit_ros_bridge)
endif()
if(ADIT_ROS_BRIDGE_TEST)  # a PX4 offboard node (rospy) flies a scenario through adit-ros
  # NAME: the time mode and the setpoint topic; then adit-ros's and the node's settings.
  foreach(variant "realtime;ADIT_ROS_RTF=4"
                  "lockstep_raw_setpoints_rgb_people_truth;ADIT_ROS_TIME=lockstep;ADIT_ROS_RTF=4;OFFBOARD_SETPOINTS=raw;SCENARIO=offboard_people.lua;RUN_FLAGS=--ground-truth")
    list(POP_FRONT variant name)
    add_test(NAME ros.offboard_node_flies_through_the_bridge.${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/bridge.sh $<TARGET_FILE:adit> ${PROJECT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/ros/bridge_${name} ${PROJECT_BINARY_DIR}/ros/python ${variant})
    set_tests_properties(ros.offboard_node_flies_through_the_bridge.${name} PROPERTIES TIMEOUT 300
                         ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endforeach()
  if(ADIT_BAG)  # adit run --bag, read back with python3-rosbag
    add_test(NAME ros.bag_records_the_run_without_changing_it
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/bag.sh $<TARGET_FILE:adit> ${PROJECT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/ros/bag ${PROJECT_BINARY_DIR}/ros/python)
    set_tests_properties(ros.bag_records_the_run_without_changing_it PROPERTIES TIMEOUT 300 FIXTURES_SETUP ros_bag
                         ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
    find_program(ADIT_RVIZ rviz)
    find_program(ADIT_XVFB Xvfb)
    find_program(ADIT_XWD xwd)
    if(ADIT_RVIZ AND ADIT_XVFB AND ADIT_XWD)  # rviz draws that bag with ros/rviz/adit.rviz under Xvfb
      add_test(NAME ros.rviz_draws_a_bag_of_a_run
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/rviz.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ros/rviz
                       ${CMAKE_CURRENT_BINARY_DIR}/ros/bag/run.bag ${PROJECT_BINARY_DIR}/ros/python)
      set_tests_properties(ros.rviz_draws_a_bag_of_a_run PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED ros_bag)
    endif()
  endif()
  # adit matrix --ros and adit sweep --ros: each run its own roscore and offboard node (ADIT_ROS_LAUNCH)
  add_test(NAME ros.matrix_and_sweep_run_a_ros_stack_per_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/matrix.sh $<TARGET_FILE:adit> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/ros/matrix ${PROJECT_BINARY_DIR}/ros/python)
  set_tests_properties(ros.matrix_and_sweep_run_a_ros_stack_per_run PROPERTIES TIMEOUT 300
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  # adit's own stack as a ROS node flies the reference mission through the bridge
  add_test(NAME ros.onboard_node_flies_the_reference_mission
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/onboard_node.sh $<TARGET_FILE:adit> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/ros/onboard_node $<TARGET_FILE:adit-onboard-ros>)
  set_tests_properties(ros.onboard_node_flies_the_reference_mission PROPERTIES TIMEOUT 1200
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  add_test(NAME ros.bridge_starts_its_own_roscore_and_refuses_bad_settings
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/own_master.sh $<TARGET_FILE:adit> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/ros/own_master)
  set_tests_properties(ros.bridge_starts_its_own_roscore_and_refuses_bad_settings PROPERTIES TIMEOUT 120
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endif()

# The world's tests link the physics alone (no OSMesa, no libav); rendering has its own.
adit_test(engine_tests
  SOURCES engine/battery_test.cpp engine/rotor_test.cpp engine/vehicle_def_test.cpp engine/wind_test.cpp
          engine/actors_test.cpp engine/tunnel_test.cpp engine/mesh_test.cpp engine/world_test.cpp
          engine/def_validation_test.cpp engine/mesh_simplify_test.cpp
  LIBS adit_engine)

adit_test(render_tests
  SOURCES engine/renderer_test.cpp engine/sensors_test.cpp engine/video_writer_test.cpp engine/font_test.cpp
          engine/yuv420_test.cpp
  LIBS adit_render PkgConfig::LIBAV)

adit_test(scripting_tests SOURCES scripting/table_reader_test.cpp scripting/scenario_loader_test.cpp scripting/proposal_test.cpp
  LIBS adit_scripting lua54)

adit_test(sim_tests SOURCES sim/mission_test.cpp sim/mapped_fraction_test.cpp sim/motion_profile_test.cpp sim/simulation_test.cpp sim/robustness_test.cpp sim/script_test.cpp sim/report_test.cpp e2e/scenarios_test.cpp
  LIBS adit_sim nlohmann_json::nlohmann_json PkgConfig::LIBAV)

# adit with the tests' fault hooks (a run that aborts): built here, never installed.
add_executable(adit_with_faults support/adit_with_faults.cpp)
target_link_libraries(adit_with_faults PRIVATE adit_cli adit_warnings)

adit_test(cli_tests SOURCES cli/stats_test.cpp cli/cross_entropy_test.cpp cli/local_search_test.cpp cli/flags_test.cpp e2e/cli_test.cpp e2e/hardening_test.cpp
  LIBS adit_cli nlohmann_json::nlohmann_json PkgConfig::LIBAV)
add_dependencies(cli_tests adit adit_with_faults)
# The sampling methods end to end: hundreds of missions each, several minutes in the
# sanitizer build, so they start first and have more time.
adit_test(sampling_tests SOURCES e2e/importance_test.cpp LIBS adit_cli nlohmann_json::nlohmann_json
  TIMEOUT 1500 COST 1000)
add_dependencies(sampling_tests adit)
target_compile_definitions(cli_tests PRIVATE ADIT_FAULTS_BINARY="$<TARGET_FILE:adit_with_faults>")

# Layering: adit_autonomy must not link or include the engine, Bullet, Lua or OSMesa.
# The engine sees only the interface headers of the autonomy, never its library.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/autonomy_links.txt
     CONTENT "$<TARGET_PROPERTY:adit_autonomy,LINK_LIBRARIES>;$<TARGET_PROPERTY:adit_autonomy,INTERFACE_LINK_LIBRARIES>;$<TARGET_PROPERTY:adit_autonomy,INCLUDE_DIRECTORIES>\n")
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/engine_links.txt
     CONTENT "$<TARGET_PROPERTY:adit_engine,LINK_LIBRARIES>;$<TARGET_PROPERTY:adit_engine,INTERFACE_LINK_LIBRARIES>\n")
# The companion side (the protocol and adit-onboard) links the autonomy and protobuf only.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/companion_links.txt
     CONTENT "$<TARGET_PROPERTY:adit_protocol,LINK_LIBRARIES>;$<TARGET_PROPERTY:adit-onboard,LINK_LIBRARIES>\n")
add_test(NAME layering.autonomy_is_isolated
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DLINKS_FILE=${CMAKE_CURRENT_BINARY_DIR}/autonomy_links.txt
                 -DENGINE_LINKS_FILE=${CMAKE_CURRENT_BINARY_DIR}/engine_links.txt
                 -DCOMPANION_LINKS_FILE=${CMAKE_CURRENT_BINARY_DIR}/companion_links.txt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.cmake)

# Golden bad inputs: each file in golden/ names the command, the exit code and the message.
file(GLOB golden_inputs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/golden ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.lua)
foreach(g IN LISTS golden_inputs)
  get_filename_component(stem ${g} NAME_WE)
  add_test(NAME golden.${stem}
           COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/golden -DNAME=${g}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/golden_runs -P ${CMAKE_CURRENT_SOURCE_DIR}/golden/check.cmake)
  set_tests_properties(golden.${stem} PROPERTIES TIMEOUT 300
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()

# The scenario loader under libFuzzer: the sanitizer build configures a clang build of the
# loader next to it and runs the fuzzer for a bounded time over the project's scenarios.
if(ADIT_SANITIZE)
  find_program(ADIT_CLANGXX NAMES clang++-14 clang++)
  if(NOT ADIT_CLANGXX)
    message(FATAL_ERROR "the sanitizer build runs the loader's fuzzer and needs clang++ (tools/install-deps.sh installs it)")
  endif()
  include(ExternalProject)
  ExternalProject_Add(adit_fuzz
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz-build
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${ADIT_CLANGXX} -DADIT_FUZZ=ON -DCMAKE_BUILD_TYPE=Debug
    BUILD_COMMAND ${CMAKE_COMMAND} --build . --target fuzz_scenario_loader fuzz_companion_decoder
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    USES_TERMINAL_BUILD OFF)
  add_test(NAME fuzz.scenario_loader
           COMMAND ${CMAKE_COMMAND} -DFUZZER=${CMAKE_BINARY_DIR}/fuzz-build/fuzz/fuzz_scenario_loader
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz_work -DSECONDS=90
                   -P ${PROJECT_SOURCE_DIR}/fuzz/run_fuzz.cmake)
  set_tests_properties(fuzz.scenario_loader PROPERTIES TIMEOUT 600
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  # What a companion client sends, from an empty corpus (the fuzzer finds the wire format).
  add_test(NAME fuzz.companion_decoder
           COMMAND ${CMAKE_COMMAND} -DFUZZER=${CMAKE_BINARY_DIR}/fuzz-build/fuzz/fuzz_companion_decoder
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz_companion -DSECONDS=45
                   -DNO_SEEDS=ON -P ${PROJECT_SOURCE_DIR}/fuzz/run_fuzz.cmake)
  set_tests_properties(fuzz.companion_decoder PROPERTIES TIMEOUT 600
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endif()

# Every shipped scenario at seed 1 ends with the exit code and in the state the table pins
# (the tutorial's files in scenarios/examples/ must pass), and the table lists them all.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/pinned/state_hashes.txt pinned_rows REGEX "^[^#]")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pinned/state_hashes.txt)
foreach(row IN LISTS pinned_rows)
  separate_arguments(fields UNIX_COMMAND "${row}")
  list(GET fields 0 file)
  list(GET fields 1 exit_code)
  list(GET fields 2 hash)
  if(file STREQUAL "scenarios/experiments/tunnel_inspection.lua")
    set(reference_hash ${hash})
  endif()
  string(REGEX REPLACE "^scenarios/|\\.lua$" "" stem "${file}")
  string(REPLACE "/" "." stem "${stem}")
  add_test(NAME pinned.${stem}
           COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DFILE=${file}
                   -DEXIT=${exit_code} -DHASH=${hash} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pinned/${stem}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/pinned/check.cmake)
  # Debian's python3 first (python3-protobuf is its): a machine may put another python3 ahead.
  set_tests_properties(pinned.${stem} PROPERTIES TIMEOUT 1500
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;PATH=/usr/bin:$ENV{PATH}")
endforeach()

# Issue 18's matrix over seeds, cut down for CI: the six experiments of docs/validation.md's
# table of seeds 1..10 pass as written on seeds 2 and 3 (seed 1 is pinned above; the wind
# tests have their own). The hall failed both until its rows ran square to the walls.
add_test(NAME experiments.pass_on_seeds_2_and_3
         COMMAND adit matrix scenarios/experiments/tunnel_inspection.lua scenarios/experiments/forklift_tunnel.lua
                 scenarios/experiments/mockup_tunnel.lua scenarios/experiments/large_hall.lua
                 scenarios/experiments/reflective_mapping.lua scenarios/experiments/position_mode.lua
                 --seeds 2..3 --jobs 2
                 --out ${CMAKE_CURRENT_BINARY_DIR}/experiments_seeds
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(experiments.pass_on_seeds_2_and_3 PROPERTIES TIMEOUT 1500 PROCESSORS 2
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")

# The companion boundary is the real one: the reference mission with the onboard stack in
# its own process (adit-onboard, over the protocol's socket) is the pinned run, bit for bit,
# and its map.bt is the in-process run's.
add_test(NAME companion.onboard_process_is_the_pinned_run
         COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DFILE=scenarios/experiments/tunnel_inspection.lua -DEXIT=0 -DHASH=${reference_hash}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/companion/onboard_process -DFLAGS=--onboard-process
                 -DSAME_MAP=${CMAKE_CURRENT_BINARY_DIR}/pinned/experiments.tunnel_inspection/map.bt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/pinned/check.cmake)
# The in-process run's map is a fixture: `ctest -R companion.onboard` runs it first too.
set_tests_properties(pinned.experiments.tunnel_inspection PROPERTIES FIXTURES_SETUP reference_map)
set_tests_properties(companion.onboard_process_is_the_pinned_run PROPERTIES TIMEOUT 1500
                     FIXTURES_REQUIRED reference_map
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# A matrix of the autonomy experiments with every onboard stack in adit-onboard: the pinned runs.
add_test(NAME companion.matrix_onboard_process_is_the_pinned_runs
         COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DTABLE=${CMAKE_CURRENT_SOURCE_DIR}/pinned/state_hashes.txt
                 "-DFILES=scenarios/experiments/forklift_tunnel.lua;scenarios/experiments/mockup_tunnel.lua"
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/companion/matrix -P ${CMAKE_CURRENT_SOURCE_DIR}/companion/matrix_onboard.cmake)
set_tests_properties(companion.matrix_onboard_process_is_the_pinned_runs PROPERTIES TIMEOUT 3000
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# The example over localhost TCP, and with a client started by hand (--connect): the same
# run as the pinned one over the Unix socket.
foreach(row IN LISTS pinned_rows)
  if(row MATCHES "^scenarios/examples/08_python_client.lua [0-9]+ ([0-9a-f]+)")
    set(python_hash ${CMAKE_MATCH_1})
  endif()
endforeach()
add_test(NAME companion.tcp_is_the_unix_socket_run
         COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DFILE=tests/companion/tcp_client.lua -DEXIT=0 -DHASH=${python_hash}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/companion/tcp -P ${CMAKE_CURRENT_SOURCE_DIR}/pinned/check.cmake)
add_test(NAME companion.connect_waits_for_a_client_started_by_hand
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/companion/connect.sh $<TARGET_FILE:adit> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/companion/connect ${python_hash})
set_tests_properties(companion.tcp_is_the_unix_socket_run companion.connect_waits_for_a_client_started_by_hand
                     PROPERTIES TIMEOUT 300
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;PATH=/usr/bin:$ENV{PATH}")
add_test(NAME companion.rgb_and_segmentation_reach_the_client
         COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/companion/rgb_client.lua
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/companion/rgb -P ${CMAKE_CURRENT_SOURCE_DIR}/companion/rgb_client.cmake)
set_tests_properties(companion.rgb_and_segmentation_reach_the_client PROPERTIES TIMEOUT 600
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;PATH=/usr/bin:$ENV{PATH}")
add_test(NAME companion.landed_is_the_land_detectors
         COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/companion/landed_client.lua
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/companion/landed -P ${CMAKE_CURRENT_SOURCE_DIR}/companion/landed_client.cmake)
set_tests_properties(companion.landed_is_the_land_detectors PROPERTIES TIMEOUT 600
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;PATH=/usr/bin:$ENV{PATH}")
add_test(NAME companion.mapped_fraction_reads_the_map_of_adit_onboard
         COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/companion/mapped_by_process.lua
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/companion/mapped -P ${CMAKE_CURRENT_SOURCE_DIR}/companion/mapped_by_process.cmake)
set_tests_properties(companion.mapped_fraction_reads_the_map_of_adit_onboard PROPERTIES TIMEOUT 900
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# A sweep whose client crashes in some runs records them as errors and goes on.
add_test(NAME companion.sweep_goes_on_past_crashing_clients
         COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/companion/sweep_clients.lua
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/companion/sweep -P ${CMAKE_CURRENT_SOURCE_DIR}/companion/sweep_clients.cmake)
set_tests_properties(companion.sweep_goes_on_past_crashing_clients PROPERTIES TIMEOUT 600
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;PATH=/usr/bin:$ENV{PATH}")
# A client that misbehaves ends its run with verdict error (exit 3) and a reason naming the
# field or the event, within its timeout (2 s); the run never hangs.
foreach(case "hang|no answer within 2 s" "crash|exit status 1; its last line on stderr: RuntimeError"
             "close|closed the connection" "garbage|malformed message" "huge|more than the limit"
             "nan|action.setpoint.p_WB.z: not a finite number" "hello_again|expected an action"
             "bad_form|action.setpoint.form: unknown form 7" "long_state|longer than 64 characters"
             "version|protocol version 99, adit speaks version 1" "rate|hello.rate_hz: expected 1..1000"
             "stride|hello.depth_pixel_stride: expected 0..64"
             "no_connect|ended before connecting; the client ended with exit status 5")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 mode)
  list(GET parts 1 reason)
  add_test(NAME companion.bad_client_${mode}
           COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/companion/bad_client.lua
                   -DMODE=${mode} "-DREASON=${reason}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/companion/bad_${mode}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/companion/bad_client.cmake)
  set_tests_properties(companion.bad_client_${mode} PROPERTIES TIMEOUT 120
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;PATH=/usr/bin:$ENV{PATH}")
endforeach()
add_test(NAME pinned.table_lists_every_scenario
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DTABLE=${CMAKE_CURRENT_SOURCE_DIR}/pinned/state_hashes.txt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/pinned/coverage.cmake)
add_test(NAME docs.scenarios_run
         COMMAND ${CMAKE_COMMAND} -DADIT=$<TARGET_FILE:adit> "-DDOCS=${PROJECT_SOURCE_DIR}/docs/scenarios.md;${PROJECT_SOURCE_DIR}/README.md"
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/docs_examples -P ${CMAKE_CURRENT_SOURCE_DIR}/docs_examples.cmake)
set_tests_properties(docs.scenarios_run PROPERTIES TIMEOUT 900
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")

# A sweep as a real Slurm job array on a one-node cluster started by the test (root only).
add_test(NAME slurm.sweep_job_array
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/sweep_job_array.sh $<TARGET_FILE:adit>
                 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/sweep_demo.lua ${CMAKE_CURRENT_BINARY_DIR}/slurm_work)
set_tests_properties(slurm.sweep_job_array PROPERTIES TIMEOUT 900 RUN_SERIAL ON
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")

# The fitted twin reproduces the published hover wind table (docs/validation.md): every
# cell within 30 %, x rising with the wind level, y flat; the mean of seeds 1..4.
add_test(NAME calibration.hover_table COMMAND calibrate_hover --check --seeds 4 --jobs 2)
set_tests_properties(calibration.hover_table PROPERTIES TIMEOUT 1200
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
