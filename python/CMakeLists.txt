# The Python client's generated message module, next to the package (python/adit_client/),
# made by Debian's protoc from the one schema.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_SOURCE_DIR}/adit_client/companion_pb2.py
  COMMAND protobuf::protoc --python_out=${CMAKE_CURRENT_SOURCE_DIR}/adit_client -I${PROJECT_SOURCE_DIR}/protocol
          ${PROJECT_SOURCE_DIR}/protocol/companion.proto
  DEPENDS ${PROJECT_SOURCE_DIR}/protocol/companion.proto
  COMMENT "protoc: the Python client's companion_pb2.py")
add_custom_target(adit_python_client ALL DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adit_client/companion_pb2.py)
