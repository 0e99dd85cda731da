cmake_minimum_required(VERSION 3.25)
project(adit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ADIT_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(ADIT_BUILD_TESTS "Build the tests" ON)
option(ADIT_FUZZ "Build only the scenario loader's libFuzzer target (clang)" OFF)
if(ADIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ADIT_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=address,undefined)
  set(ADIT_BUILD_TESTS OFF)
elseif(ADIT_SANITIZE)
  # -O1 as ASan recommends: Debug at -O0 makes the rendering tests needlessly slow.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings stay private to our targets.
add_library(adit_warnings INTERFACE)
target_compile_options(adit_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

# ---- dependencies, each found once -------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Bullet: Debian ships a double-precision build next to the float one. We use only the
# float64 libraries and define BT_USE_DOUBLE_PRECISION everywhere Bullet headers are seen.
find_library(BULLET_DYNAMICS_F64 BulletDynamics-float64 REQUIRED)
find_library(BULLET_COLLISION_F64 BulletCollision-float64 REQUIRED)
find_library(BULLET_LINEARMATH_F64 LinearMath-float64 REQUIRED)
find_path(BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
add_library(bullet_f64 INTERFACE)
target_include_directories(bullet_f64 SYSTEM INTERFACE ${BULLET_INCLUDE_DIR})
target_compile_definitions(bullet_f64 INTERFACE BT_USE_DOUBLE_PRECISION)
target_link_libraries(bullet_f64 INTERFACE ${BULLET_DYNAMICS_F64} ${BULLET_COLLISION_F64} ${BULLET_LINEARMATH_F64})

find_package(assimp REQUIRED)
find_package(octomap REQUIRED)  # Debian's CMake config provides the imported target `octomap`

# Off-screen OpenGL: Debian's libosmesa6 (gallium llvmpipe) exports the GL entry points too.
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
add_library(osmesa INTERFACE)
target_include_directories(osmesa SYSTEM INTERFACE ${OSMESA_INCLUDE_DIR})
target_link_libraries(osmesa INTERFACE ${OSMESA_LIBRARY})

# Lua 5.4 built as C++ (Debian's liblua5.4-c++): lua_error unwinds C++ frames properly.
find_library(LUA54_CXX lua5.4-c++ REQUIRED)
find_path(LUA54_INCLUDE_DIR lua.hpp PATH_SUFFIXES lua5.4 REQUIRED)
add_library(lua54 INTERFACE)
target_include_directories(lua54 SYSTEM INTERFACE ${LUA54_INCLUDE_DIR})
target_link_libraries(lua54 INTERFACE ${LUA54_CXX})

find_package(nlohmann_json 3 REQUIRED)
# Planning: OMPL and FCL through their CMake configs (their .pc files force old -std= flags).
# OMPL's config gives variables, not a target; wrap them in one.
find_package(ompl REQUIRED)
add_library(ompl_lib INTERFACE)
target_include_directories(ompl_lib SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ompl_lib INTERFACE ${OMPL_LIBRARIES})
find_package(fcl 0.7 REQUIRED)  # imported target `fcl`, built with OctoMap support

# Video: Debian's FFmpeg libraries (libavcodec carries libx264). They have no CMake config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)

# The companion protocol's schema: Debian's protobuf-compiler and libprotobuf-dev.
find_package(Protobuf REQUIRED)

# ---- our targets: the layering is the link graph -----------------------------------------
add_subdirectory(autonomy)   # Eigen, OctoMap, OMPL, FCL; nothing of ours
add_subdirectory(protocol)   # protobuf + the autonomy's interface: the companion boundary
add_subdirectory(engine)     # Bullet, assimp, Eigen; nothing of Lua or the autonomy
add_subdirectory(scripting)  # Lua -> plain *Def structs of the engine
if(ADIT_FUZZ)
  add_subdirectory(fuzz)     # the loader alone, built with clang and libFuzzer
  return()
endif()
add_subdirectory(onboard)    # adit-onboard: the onboard stack as a companion process
add_subdirectory(python)     # the Python client's generated module
add_subdirectory(ros)        # ROS 1 when Debian's packages are there (sets ADIT_ROS)
add_subdirectory(sim)        # the run harness: wires them together
add_subdirectory(bag)        # adit run --bag (librosbag) when ROS is there
add_subdirectory(cli)        # the commands
add_subdirectory(bench)

if(ADIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
