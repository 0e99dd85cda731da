# adit's onboard stack as a companion-computer process: the autonomy library and the
# protocol, nothing of the world (tests/layering_check.cmake checks it).
add_executable(adit-onboard main.cpp)
target_link_libraries(adit-onboard PRIVATE adit_autonomy adit_protocol adit_warnings)
set_target_properties(adit-onboard PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
