# adit run --bag: the run as a ROS 1 bag (librosbag, Debian's), world side. Built where ROS is
# (ros/ sets ADIT_ROS); without it, --bag says how to get it.
if(NOT ADIT_ROS)
  return()
endif()
# Not find_package(rosbag): its config pulls pluginlib's, which runs ament's Python.
find_path(ADIT_ROSBAG_INCLUDE rosbag/bag.h)
find_library(ADIT_ROSBAG_STORAGE rosbag_storage)
find_library(ADIT_CONSOLE_BRIDGE console_bridge)  # its inline functions log through it
# Debian's pluginlib, class_loader and what they include (rosbag's header includes them) keep
# their headers a folder deeper: /usr/include/pluginlib/pluginlib/... and so on.
set(deeper "")
foreach(h pluginlib/class_loader.hpp class_loader/class_loader.hpp rcpputils/shared_library.hpp
          rcutils/allocator.h ament_index_cpp/get_package_prefix.hpp)
  get_filename_component(pkg ${h} DIRECTORY)
  find_path(ADIT_INCLUDE_${pkg} ${h} PATH_SUFFIXES ${pkg})
  if(NOT ADIT_INCLUDE_${pkg})
    message(STATUS "ROS 1: ${h} not found, adit run --bag is not built")
    return()
  endif()
  list(APPEND deeper ${ADIT_INCLUDE_${pkg}})
endforeach()
find_path(ADIT_VISUALIZATION_MSGS_INCLUDE visualization_msgs/MarkerArray.h)
if(NOT ADIT_ROSBAG_INCLUDE OR NOT ADIT_ROSBAG_STORAGE OR NOT ADIT_CONSOLE_BRIDGE OR NOT ADIT_VISUALIZATION_MSGS_INCLUDE)
  message(STATUS "ROS 1: librosbag or visualization_msgs not found, adit run --bag is not built")
  return()
endif()
add_library(adit_bag STATIC bag_recorder.cpp)
target_include_directories(adit_bag PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(adit_bag SYSTEM PRIVATE ${deeper})
target_link_libraries(adit_bag PUBLIC adit_sim adit_ros_bridge ${ADIT_ROSBAG_STORAGE} ${ADIT_CONSOLE_BRIDGE}
                                PRIVATE adit_warnings)
target_compile_definitions(adit_bag INTERFACE ADIT_HAS_BAG=1)
set(ADIT_BAG ON PARENT_SCOPE)
