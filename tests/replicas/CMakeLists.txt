# Two replicas behind nginx on loopback (docker/run-replicas), driven by the Python client.
add_test(NAME replicas_behind_nginx
  COMMAND ${VANTAGE_DEBIAN_PYTHON} -m unittest -v test_replicas
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(replicas_behind_nginx PROPERTIES
  TIMEOUT 180
  ENVIRONMENT
    "PYTHONPATH=${VANTAGE_PYTHON_DIR}:${PROJECT_SOURCE_DIR}/tests/python;VANTAGE_SERVER=$<TARGET_FILE:vantage-server>;VANTAGE_RUN_REPLICAS=${PROJECT_SOURCE_DIR}/docker/run-replicas;PYTHONDONTWRITEBYTECODE=1")
