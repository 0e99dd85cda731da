# The RGB camera with segmentation reaches a client: frames at the camera's 10 Hz, real
# pixels (not black), several label classes and the worker's instance pixels.
#   -DADIT=adit -DSCENARIO=rgb_client.lua -DOUT=dir
include(${CMAKE_CURRENT_LIST_DIR}/client_values.cmake)
adit_client_values(rgb_frames label_classes max_instance_pixels mean_brightness)
foreach(check "rgb_frames;40" "label_classes;3" "max_instance_pixels;100" "mean_brightness;5")
  list(GET check 0 name)
  list(GET check 1 least)
  if(${name} LESS least)
    message(FATAL_ERROR "companion.values.${name} = ${${name}}, expected at least ${least}")
  endif()
endforeach()
