# The RGB camera with segmentation reaches a client: frames at the camera's 10 Hz, real
# pixels (not black), several label classes and the worker's instance pixels.
#   -DADIT=adit -DSCENARIO=rgb_client.lua -DOUT=dir
execute_process(COMMAND "${ADIT}" run "${SCENARIO}" --quiet --out "${OUT}" RESULT_VARIABLE rc ERROR_VARIABLE err
                TIMEOUT 600)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit ${rc}\n${err}")
endif()
file(READ "${OUT}/report.json" report)
foreach(check "rgb_frames;40" "label_classes;3" "max_instance_pixels;100" "mean_brightness;5")
  list(GET check 0 name)
  list(GET check 1 least)
  string(JSON v GET "${report}" companion values ${name})
  if(v LESS least)
    message(FATAL_ERROR "companion.values.${name} = ${v}, expected at least ${least}")
  endif()
endforeach()
