# The Python client and example against a real vantage-server, with Debian's Python (the one
# that has grpcio and protobuf).
find_program(VANTAGE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME python_client
  COMMAND ${VANTAGE_DEBIAN_PYTHON} -m unittest -v test_client test_secure
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_client PROPERTIES
  TIMEOUT 120
  ENVIRONMENT
    "PYTHONPATH=${VANTAGE_PYTHON_DIR}:${PROJECT_SOURCE_DIR}/client/python;VANTAGE_SERVER=$<TARGET_FILE:vantage-server>;VANTAGE_SIM=$<TARGET_FILE:vantage-sim>;PYTHONDONTWRITEBYTECODE=1")
