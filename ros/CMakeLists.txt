# ROS 1, from Debian's packages (tools/install-deps.sh): the messages and services of MAVROS
# the bridge speaks. mavros_msgs is not in Debian, so the project carries the definitions it
# uses (mavros_msgs/msg, mavros_msgs/srv) and generates their C++ headers with Debian's
# gencpp against Debian's std_msgs and geometry_msgs; tests/ros/msgs_test.cpp pins their MD5
# sums to the real package's, so a node built against the real mavros_msgs talks to ours.
# Without ROS the rest of adit builds as before (ADIT_ROS is OFF).
find_path(ADIT_ROS_INCLUDE_DIR ros/message_traits.h)
find_program(ADIT_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
find_program(ADIT_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, which has genmsg
find_path(ADIT_STD_MSGS_DIR Header.msg PATHS /usr/share/std_msgs/msg NO_DEFAULT_PATH)
find_path(ADIT_GEOMETRY_MSGS_DIR Point.msg PATHS /usr/share/geometry_msgs/msg NO_DEFAULT_PATH)
find_path(ADIT_GENCPP_TEMPLATES msg.h.template PATHS /usr/share/gencpp NO_DEFAULT_PATH)
find_path(ADIT_SENSOR_MSGS_INCLUDE sensor_msgs/Image.h)
find_path(ADIT_TF2_MSGS_INCLUDE tf2_msgs/TFMessage.h)
find_library(ADIT_ROSTIME rostime)
find_library(ADIT_ROSCPP_SERIALIZATION roscpp_serialization)
find_library(ADIT_ROS_CPP_COMMON cpp_common)

set(ADIT_ROS OFF PARENT_SCOPE)
foreach(v ADIT_ROS_INCLUDE_DIR ADIT_SENSOR_MSGS_INCLUDE ADIT_TF2_MSGS_INCLUDE ADIT_GENCPP ADIT_ROS_PYTHON ADIT_STD_MSGS_DIR ADIT_GEOMETRY_MSGS_DIR
          ADIT_GENCPP_TEMPLATES ADIT_ROSTIME ADIT_ROSCPP_SERIALIZATION ADIT_ROS_CPP_COMMON)
  if(NOT ${v})
    message(STATUS "ROS 1: ${v} not found, the ROS bridge is not built (tools/install-deps.sh installs it)")
    return()
  endif()
endforeach()
set(ADIT_ROS ON PARENT_SCOPE)
message(STATUS "ROS 1: found (Debian's packages); building the mavros_msgs headers")

# Each message package: C++ headers (gencpp) under include/PKG, and Python modules (genpy)
# for rospy nodes such as the bridge's test node, on PYTHONPATH as ${CMAKE_CURRENT_BINARY_DIR}/python.
find_program(ADIT_GENPY_MSG genmsg_py.py PATHS /usr/lib/genpy NO_DEFAULT_PATH)
find_program(ADIT_GENPY_SRV gensrv_py.py PATHS /usr/lib/genpy NO_DEFAULT_PATH)
set(ADIT_ROS_MSG_PATHS -I std_msgs:${ADIT_STD_MSGS_DIR} -I geometry_msgs:${ADIT_GEOMETRY_MSGS_DIR})
function(adit_ros_messages pkg)
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${pkg})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/include/${pkg})
  set(paths -I ${pkg}:${dir}/msg ${ADIT_ROS_MSG_PATHS})
  file(GLOB msgs CONFIGURE_DEPENDS ${dir}/msg/*.msg)
  file(GLOB srvs CONFIGURE_DEPENDS ${dir}/srv/*.srv)
  set(headers "")
  foreach(f ${msgs} ${srvs})
    get_filename_component(name ${f} NAME_WE)
    get_filename_component(ext ${f} EXT)
    set(made ${out}/${name}.h)
    if(ext STREQUAL ".srv")
      list(APPEND made ${out}/${name}Request.h ${out}/${name}Response.h)
    endif()
    add_custom_command(OUTPUT ${made}
                       COMMAND ${ADIT_ROS_PYTHON} ${ADIT_GENCPP} ${f} -p ${pkg} -o ${out} -e ${ADIT_GENCPP_TEMPLATES} ${paths}
                       DEPENDS ${f} ${msgs}
                       COMMENT "gencpp: ${pkg}/${name}")
    list(APPEND headers ${made})
  endforeach()
  add_custom_target(${pkg}_headers DEPENDS ${headers})
  if(NOT (ADIT_GENPY_MSG AND ADIT_GENPY_SRV))
    return()
  endif()
  set(py ${CMAKE_CURRENT_BINARY_DIR}/python/${pkg})
  set(files ${py}/__init__.py)
  set(cmds COMMAND ${ADIT_ROS_PYTHON} ${ADIT_GENPY_MSG} --initpy -p ${pkg} -o ${py}/msg)
  foreach(f ${msgs})
    get_filename_component(name ${f} NAME_WE)
    list(APPEND files ${py}/msg/_${name}.py)
    list(PREPEND cmds COMMAND ${ADIT_ROS_PYTHON} ${ADIT_GENPY_MSG} -p ${pkg} ${paths} -o ${py}/msg ${f})
  endforeach()
  foreach(f ${srvs})
    get_filename_component(name ${f} NAME_WE)
    list(APPEND files ${py}/srv/_${name}.py)
    list(PREPEND cmds COMMAND ${ADIT_ROS_PYTHON} ${ADIT_GENPY_SRV} -p ${pkg} ${paths} -o ${py}/srv ${f})
  endforeach()
  if(srvs)
    list(APPEND cmds COMMAND ${ADIT_ROS_PYTHON} ${ADIT_GENPY_SRV} --initpy -p ${pkg} -o ${py}/srv)
  endif()
  add_custom_command(OUTPUT ${files} ${cmds} COMMAND ${CMAKE_COMMAND} -E touch ${py}/__init__.py
                     DEPENDS ${msgs} ${srvs} COMMENT "genpy: ${pkg} for rospy")
  add_custom_target(${pkg}_python ALL DEPENDS ${files})
endfunction()
adit_ros_messages(mavros_msgs)
adit_ros_messages(adit_msgs)  # the project's own: the person detector's output

# The generated headers and what they need of roscpp's serialization and time.
add_library(adit_mavros_msgs INTERFACE)
add_dependencies(adit_mavros_msgs mavros_msgs_headers adit_msgs_headers)
target_include_directories(adit_mavros_msgs INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_include_directories(adit_mavros_msgs SYSTEM INTERFACE ${ADIT_ROS_INCLUDE_DIR})
target_link_libraries(adit_mavros_msgs INTERFACE ${ADIT_ROSCPP_SERIALIZATION} ${ADIT_ROSTIME} ${ADIT_ROS_CPP_COMMON})

# The bridge: PX4's offboard mode rules (pure, unit-tested) and adit-ros, the companion
# client that speaks MAVROS's topics and services (roscpp, Debian's message packages).
add_library(adit_px4_modes STATIC bridge/px4_modes.cpp)
target_include_directories(adit_px4_modes PUBLIC bridge)
target_link_libraries(adit_px4_modes PUBLIC adit_autonomy_interface PRIVATE adit_warnings)
# The bridge's pure parts: ROS messages to setpoints and adit's samples to the drivers'
# messages, its options and its roscore (tests/ros/*_test.cpp).
add_library(adit_ros_bridge STATIC bridge/setpoints.cpp bridge/sensor_messages.cpp bridge/from_ros.cpp bridge/options.cpp
                                   bridge/master.cpp)
target_link_libraries(adit_ros_bridge PUBLIC adit_px4_modes adit_mavros_msgs PRIVATE adit_warnings)

find_package(roscpp CONFIG QUIET)
if(NOT roscpp_FOUND)
  message(STATUS "ROS 1: roscpp not found, adit-ros is not built")
  return()
endif()
add_executable(adit-ros bridge/main.cpp bridge/publisher.cpp)
target_include_directories(adit-ros SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS})
target_link_libraries(adit-ros PRIVATE adit_ros_bridge adit_protocol ${roscpp_LIBRARIES} adit_warnings)
set_target_properties(adit-ros PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
find_program(ADIT_ROSCORE roscore)
if(ADIT_ROSCORE AND TARGET mavros_msgs_python)
  set(ADIT_ROS_BRIDGE_TEST ON PARENT_SCOPE)  # roscore, rospy and the mavros_msgs modules are there
endif()

# adit's onboard stack as a ROS node (docs/ros.md): the autonomy library and roscpp, nothing
# of the world; it talks to adit-ros as it would to MAVROS and the RealSense driver.
add_executable(adit-onboard-ros onboard_node/main.cpp)
target_include_directories(adit-onboard-ros SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS})
target_link_libraries(adit-onboard-ros PRIVATE adit_ros_bridge adit_autonomy ${roscpp_LIBRARIES} adit_warnings)
set_target_properties(adit-onboard-ros PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
