# The onboard stack. It must build as a library you could put on the drone: its only
# dependencies are Eigen (and later OctoMap, OMPL, FCL). It never links or includes the
# engine, Bullet, Lua or OSMesa; tests/layering_check.cmake fails the tests if it does.
add_library(adit_autonomy STATIC
  src/flight_controller.cpp
)
target_include_directories(adit_autonomy PUBLIC include)
target_link_libraries(adit_autonomy PUBLIC Eigen3::Eigen PRIVATE adit_warnings)
