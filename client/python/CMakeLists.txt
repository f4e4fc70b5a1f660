# Python stubs for the wire contract, generated at build time with Debian's protoc and
# grpc_python_plugin into <build>/python (not committed).
find_program(VANTAGE_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(VANTAGE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
set(python_stubs
  ${VANTAGE_PYTHON_DIR}/vantage/v1/planner_pb2.py
  ${VANTAGE_PYTHON_DIR}/vantage/v1/planner_pb2_grpc.py)
add_custom_command(
  OUTPUT ${python_stubs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${VANTAGE_PYTHON_DIR}
  COMMAND protobuf::protoc
    --proto_path=${VANTAGE_PROTO_ROOT}
    --python_out=${VANTAGE_PYTHON_DIR}
    --grpc_python_out=${VANTAGE_PYTHON_DIR}
    --plugin=protoc-gen-grpc_python=${VANTAGE_GRPC_PYTHON_PLUGIN}
    ${VANTAGE_PROTO_FILE}
  DEPENDS ${VANTAGE_PROTO_FILE}
  COMMENT "Generating Python stubs from planner.proto")
add_custom_target(vantage_python_stubs ALL DEPENDS ${python_stubs})
