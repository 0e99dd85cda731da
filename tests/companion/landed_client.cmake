# FcStatus.landed is the flight controller's land detector: armed and idle on the ground it
# says landed, hovering it does not, and after LAND it does again.
#   -DADIT=adit -DSCENARIO=landed_client.lua -DOUT=dir
include(${CMAKE_CURRENT_LIST_DIR}/client_values.cmake)
adit_client_values(armed_on_ground landed_on_ground in_air landed_in_air landed_at_end)
if(armed_on_ground LESS 50 OR NOT landed_on_ground EQUAL armed_on_ground)
  message(FATAL_ERROR "armed on the ground: landed in ${landed_on_ground} of ${armed_on_ground} steps")
endif()
if(in_air LESS 100 OR NOT landed_in_air EQUAL 0)
  message(FATAL_ERROR "hovering: landed in ${landed_in_air} of ${in_air} steps")
endif()
if(NOT landed_at_end EQUAL 1)
  message(FATAL_ERROR "not landed after LAND")
endif()
