# Fails when the autonomy library links or includes anything of the world side, or when the
# engine links the autonomy library (it may see only the interface headers), Lua or scripting.

# Fails if a source under dir includes a header matching the regex.
function(forbid_includes dir regex what)
  file(GLOB_RECURSE sources ${SOURCE_DIR}/${dir}/*.cpp ${SOURCE_DIR}/${dir}/*.hpp ${SOURCE_DIR}/${dir}/*.h)
  foreach(f ${sources})
    file(STRINGS ${f} includes REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${includes})
      if(line MATCHES "${regex}")
        message(FATAL_ERROR "${f}: ${what} must not include this: ${line}")
      endif()
    endforeach()
  endforeach()
endfunction()

# Fails if the link/include properties in file match any of the regexes.
function(forbid_links file what)
  file(READ ${file} links)
  foreach(bad ${ARGN})
    if(links MATCHES "${bad}")
      message(FATAL_ERROR "${what} links or sees '${bad}': ${links}")
    endif()
  endforeach()
endfunction()

forbid_links(${LINKS_FILE} adit_autonomy adit_engine adit_render adit_scripting adit_sim adit_cli bullet Bullet lua
             OSMesa osmesa assimp engine/include scripting/include)
forbid_includes(autonomy "(bt[A-Z][A-Za-z]*\\.h|Bullet|LinearMath|lua|lauxlib|GL/|osmesa|assimp|engine/|scripting/|cli/)"
                "the autonomy library")
forbid_links(${ENGINE_LINKS_FILE} adit_engine "adit_autonomy([^_]|$)" adit_scripting adit_sim adit_cli lua
             # the physics does not render: OSMesa and libav are adit_render's
             adit_render osmesa OSMesa LIBAV)
# The scenario language turns Lua into Defs: it sees no renderer, scene, sensor suite or video.
forbid_includes(scripting "engine/(renderer|scene|sensors|video_frame|video_writer|font)\\.hpp" "the scripting library")
forbid_includes(engine "(lua|lauxlib|scripting/|cli/|autonomy/(flight_controller|estimator|mapper)\\.hpp)" "the engine")
# The companion side: the protocol and adit-onboard see the autonomy, never the world.
forbid_links(${COMPANION_LINKS_FILE} adit_engine adit_render adit_scripting adit_sim adit_cli bullet Bullet lua
             OSMesa osmesa assimp)
forbid_includes(protocol "(bt[A-Z][A-Za-z]*\\.h|Bullet|lua|GL/|osmesa|assimp|engine/|scripting/|sim/|cli/)" "the protocol")
forbid_includes(onboard "(bt[A-Z][A-Za-z]*\\.h|Bullet|lua|GL/|osmesa|assimp|engine/|scripting/|sim/|cli/)" "adit-onboard")
forbid_includes(ros "(bt[A-Z][A-Za-z]*\\.h|Bullet|lua|GL/|osmesa|assimp|engine/|scripting/|sim/|cli/)" "adit-ros")
message(STATUS "layering ok")
