# The Python client as a package, staged at build time as a complete package root at
# <build>/python (not committed): pyproject.toml, vantage_client/ (copied from here), the wire
# stubs vantage/v1/planner_pb2{,_grpc}.py (Debian's protoc and grpc_python_plugin) and google.rpc's
# status details in vantage_client/_rpc/ (Debian's protoc, from VANTAGE_GOOGLEAPIS_ROOT). Then
# PYTHONPATH=<build>/python alone is a working tree for Debian's /usr/bin/python3, and
# `pip install <build>/python` installs it; the wheel goes to <build>/python-dist.
find_program(VANTAGE_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
# Only for the wheel: a build without Debian's Python (the container's) stages the tree alone.
find_program(VANTAGE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT VANTAGE_GOOGLEAPIS_ROOT)
  message(FATAL_ERROR "VANTAGE_GOOGLEAPIS_ROOT (set by proto/) is needed for google/rpc/*.proto")
endif()
set(VANTAGE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
set(VANTAGE_PYTHON_DIST_DIR ${CMAKE_BINARY_DIR}/python-dist CACHE INTERNAL "")

# The package's own files, copied whenever they change.
file(GLOB package_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/vantage_client/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/vantage_client/_rpc/*.py)
list(APPEND package_sources pyproject.toml vantage_client/py.typed)
set(staged)
foreach(source IN LISTS package_sources)
  get_filename_component(folder ${VANTAGE_PYTHON_DIR}/${source} DIRECTORY)
  add_custom_command(
    OUTPUT ${VANTAGE_PYTHON_DIR}/${source}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${folder}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${source}
                                     ${VANTAGE_PYTHON_DIR}/${source}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    COMMENT "Staging ${source} in ${VANTAGE_PYTHON_DIR}")
  list(APPEND staged ${source})
endforeach()

# The wire stubs, and the (empty) __init__.py files that make vantage and vantage.v1 packages.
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
add_custom_command(
  OUTPUT ${VANTAGE_PYTHON_DIR}/vantage/__init__.py ${VANTAGE_PYTHON_DIR}/vantage/v1/__init__.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${VANTAGE_PYTHON_DIR}/vantage/v1
  COMMAND ${CMAKE_COMMAND} -E touch ${VANTAGE_PYTHON_DIR}/vantage/__init__.py
  COMMAND ${CMAKE_COMMAND} -E touch ${VANTAGE_PYTHON_DIR}/vantage/v1/__init__.py
  COMMENT "Making vantage and vantage.v1 packages in ${VANTAGE_PYTHON_DIR}")
list(APPEND staged vantage/__init__.py vantage/v1/__init__.py vantage/v1/planner_pb2.py
                   vantage/v1/planner_pb2_grpc.py)

# google.rpc's Status, BadRequest and QuotaFailure, generated beside (not as) google.rpc: the
# client uses them only when googleapis-common-protos is not installed.
set(rpc_generated ${CMAKE_CURRENT_BINARY_DIR}/rpc)
set(rpc_modules status_pb2.py error_details_pb2.py)
set(rpc_outputs)
set(rpc_copies)
foreach(module IN LISTS rpc_modules)
  list(APPEND rpc_outputs ${VANTAGE_PYTHON_DIR}/vantage_client/_rpc/${module})
  list(APPEND rpc_copies COMMAND ${CMAKE_COMMAND} -E copy ${rpc_generated}/google/rpc/${module}
                                 ${VANTAGE_PYTHON_DIR}/vantage_client/_rpc/${module})
  list(APPEND staged vantage_client/_rpc/${module})
endforeach()
add_custom_command(
  OUTPUT ${rpc_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${rpc_generated}
                                             ${VANTAGE_PYTHON_DIR}/vantage_client/_rpc
  COMMAND protobuf::protoc
    --proto_path=${VANTAGE_GOOGLEAPIS_ROOT}
    --python_out=${rpc_generated}
    ${VANTAGE_GOOGLEAPIS_ROOT}/google/rpc/status.proto
    ${VANTAGE_GOOGLEAPIS_ROOT}/google/rpc/error_details.proto
  ${rpc_copies}
  DEPENDS ${VANTAGE_GOOGLEAPIS_ROOT}/google/rpc/status.proto
          ${VANTAGE_GOOGLEAPIS_ROOT}/google/rpc/error_details.proto
  COMMENT "Generating google.rpc's status details for the Python package")

set(staged_files)
foreach(file IN LISTS staged)
  list(APPEND staged_files ${VANTAGE_PYTHON_DIR}/${file})
endforeach()
add_custom_target(vantage_python_stubs ALL DEPENDS ${staged_files})

# The wheel, built by pip from a copy of exactly the staged files (pip builds in the tree it is
# given, and the staged tree stays as it is), with Debian's setuptools and wheel: no index.
file(STRINGS pyproject.toml version_line REGEX "^version = ")
string(REGEX REPLACE "^version = \"([^\"]+)\".*" "\\1" VANTAGE_PYTHON_VERSION "${version_line}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS pyproject.toml)
set(no_wheel_tools 1)
if(VANTAGE_DEBIAN_PYTHON)
  execute_process(COMMAND ${VANTAGE_DEBIAN_PYTHON} -c "import setuptools, wheel, pip"
                  RESULT_VARIABLE no_wheel_tools OUTPUT_QUIET ERROR_QUIET)
endif()
if(no_wheel_tools)
  message(STATUS "Python wheel not built: Debian's python3 lacks pip, setuptools or wheel")
  set(VANTAGE_PYTHON_WHEEL "" CACHE INTERNAL "")
else()
  set(VANTAGE_PYTHON_WHEEL
    ${VANTAGE_PYTHON_DIST_DIR}/vantage_client-${VANTAGE_PYTHON_VERSION}-py3-none-any.whl
    CACHE INTERNAL "")
  set(wheel_source ${CMAKE_CURRENT_BINARY_DIR}/wheel-source)
  set(wheel_copies)
  foreach(file IN LISTS staged)
    list(APPEND wheel_copies COMMAND ${CMAKE_COMMAND} -E copy ${VANTAGE_PYTHON_DIR}/${file}
                                     ${wheel_source}/${file})
  endforeach()
  add_custom_command(
    OUTPUT ${VANTAGE_PYTHON_WHEEL}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${wheel_source} ${VANTAGE_PYTHON_DIST_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${wheel_source}/vantage/v1
                                               ${wheel_source}/vantage_client/_rpc
    ${wheel_copies}
    COMMAND ${VANTAGE_DEBIAN_PYTHON} -m pip wheel --no-deps --no-build-isolation --no-index
            --disable-pip-version-check --quiet --wheel-dir ${VANTAGE_PYTHON_DIST_DIR}
            ${wheel_source}
    DEPENDS ${staged_files}
    COMMENT "Building the Python wheel in ${VANTAGE_PYTHON_DIST_DIR}")
  add_custom_target(vantage_python_wheel ALL DEPENDS ${VANTAGE_PYTHON_WHEEL})
endif()
