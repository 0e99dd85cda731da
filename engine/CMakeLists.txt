# The world: Bullet dynamics, the vehicle, tunnels, actors, wind. No rendering, no video.
add_library(adit_engine STATIC
  src/battery.cpp
  src/rotor.cpp
  src/vehicle_def.cpp
  src/sensors_def.cpp
  src/tunnel.cpp
  src/mesh.cpp
  src/wind.cpp
  src/actors.cpp
  src/world.cpp
  src/fd_io.cpp
  src/world_checks.cpp
  src/world_def.cpp
  src/state_hash.cpp
  src/materials.cpp
  src/primitives.cpp
  src/mesh_simplify.cpp
)
target_include_directories(adit_engine PUBLIC include)
target_link_libraries(adit_engine PUBLIC Eigen3::Eigen bullet_f64 adit_autonomy_interface PRIVATE assimp::assimp adit_warnings)

# What the world looks like: the off-screen renderer (OSMesa), the scene, the sensors that
# render (depth, RGB, segmentation, the person detector) and the ones sampled beside them,
# and the video (libav). Physics and autonomy code and tests do not link it.
add_library(adit_render STATIC
  src/renderer.cpp
  src/scene.cpp
  src/sensors.cpp
  src/video_writer.cpp
  src/yuv420.cpp
  src/video_frame.cpp
  src/font.cpp
)
target_link_libraries(adit_render PUBLIC adit_engine PRIVATE osmesa PkgConfig::LIBAV adit_warnings)
