# The boundary between the world and the onboard stack: plain data (sensor frames, state
# estimates, setpoints, motor commands), Eigen only. Both sides link it.
add_library(adit_autonomy_interface INTERFACE)
target_include_directories(adit_autonomy_interface INTERFACE interface)
target_link_libraries(adit_autonomy_interface INTERFACE Eigen3::Eigen)

# The onboard stack. It must build as a library you could put on the drone: its only
# dependencies are Eigen, OctoMap, OMPL and FCL. It never links or includes the
# engine, Bullet, Lua or OSMesa; tests/layering_check.cmake fails the tests if it does.
add_library(adit_autonomy STATIC
  src/flight_controller.cpp
  src/land_detector.cpp
  src/estimator.cpp
  src/mapper.cpp
  src/map_checker.cpp
  src/rrt_planner.cpp
  src/people_tracker.cpp
  src/path_follower.cpp
  src/inspection_planner.cpp
  src/inspection_people.cpp
  src/inspection_face.cpp
  src/map_align.cpp
  src/onboard_stack.cpp
)
target_include_directories(adit_autonomy PUBLIC include)
target_link_libraries(adit_autonomy PUBLIC adit_autonomy_interface PRIVATE octomap fcl ompl_lib adit_warnings)
