# The Python client and example against a real vantage-server, with Debian's Python (the one
# that has grpcio and protobuf), two ways: the staged package tree <build>/python alone on
# PYTHONPATH (python_client), and the package pip-installed into a fresh venv, run from a folder
# where no source tree is importable (python_client_venv).
find_program(VANTAGE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(python_client_env
  "VANTAGE_SERVER=$<TARGET_FILE:vantage-server>"
  "VANTAGE_SIM=$<TARGET_FILE:vantage-sim>"
  "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME python_client
  COMMAND ${VANTAGE_DEBIAN_PYTHON} -m unittest -v test_client test_secure
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_client PROPERTIES
  TIMEOUT 120
  ENVIRONMENT
    "PYTHONPATH=${VANTAGE_PYTHON_DIR};VANTAGE_CLIENT_EXPECTED_ROOT=${VANTAGE_PYTHON_DIR};${python_client_env}")
add_test(NAME python_client_venv
  COMMAND ${VANTAGE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_in_venv.py test_client test_secure
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_client_venv PROPERTIES
  TIMEOUT 180
  ENVIRONMENT
    "VANTAGE_PYTHON_DIR=${VANTAGE_PYTHON_DIR};VANTAGE_PYTHON_WHEEL=${VANTAGE_PYTHON_WHEEL};${python_client_env}")

# The Prometheus metrics scraped during a vantage-load run, parsed with Debian's
# python3-prometheus-client.
add_test(NAME metrics_scraped_under_load
  COMMAND ${VANTAGE_DEBIAN_PYTHON} -m unittest -v test_metrics
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(metrics_scraped_under_load PROPERTIES
  TIMEOUT 120
  ENVIRONMENT
    "VANTAGE_SERVER=$<TARGET_FILE:vantage-server>;VANTAGE_LOAD=$<TARGET_FILE:vantage-load>;PYTHONDONTWRITEBYTECODE=1")

# The browser view in headless Chromium (Debian's chromium and chromium-driver, python3-selenium),
# against a vantage-sim session; the screenshot is kept in the build tree (the README's copy is
# docs/viewer.png).
add_test(NAME viewer_in_chromium
  COMMAND ${VANTAGE_DEBIAN_PYTHON} -m unittest -v test_viewer
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(viewer_in_chromium PROPERTIES
  TIMEOUT 300
  ENVIRONMENT
    "PYTHONPATH=${VANTAGE_PYTHON_DIR};VANTAGE_SERVER=$<TARGET_FILE:vantage-server>;VANTAGE_SIM=$<TARGET_FILE:vantage-sim>;VANTAGE_VIEWER_SCREENSHOT=${CMAKE_BINARY_DIR}/viewer.png;PYTHONDONTWRITEBYTECODE=1")
