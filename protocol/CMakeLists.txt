# The companion-computer protocol: the schema (companion.proto), its generated C++ code, the
# codec to and from the plain data of autonomy/companion.hpp and the delimited-message
# channel. Both sides link it: adit's run harness and any C++ client (adit-onboard). It
# knows nothing of the world.
protobuf_generate_cpp(COMPANION_PB_SRCS COMPANION_PB_HDRS companion.proto)
add_library(adit_protocol STATIC src/codec.cpp src/channel.cpp src/shared_images.cpp ${COMPANION_PB_SRCS})
target_include_directories(adit_protocol PUBLIC include ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(adit_protocol PUBLIC adit_autonomy_interface protobuf::libprotobuf PRIVATE adit_warnings)
