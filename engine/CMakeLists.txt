add_library(adit_engine STATIC
  src/battery.cpp
  src/rotor.cpp
  src/vehicle_def.cpp
  src/tunnel.cpp
  src/mesh.cpp
  src/wind.cpp
  src/actors.cpp
  src/world.cpp
  src/state_hash.cpp
)
target_include_directories(adit_engine PUBLIC include)
target_link_libraries(adit_engine PUBLIC Eigen3::Eigen bullet_f64 PRIVATE assimp::assimp adit_warnings)
