# The Go client (client/go) against a real vantage-server, built in GOPATH mode with Debian's Go
# packages (golang-go, golang-google-grpc-dev, golang-google-genproto-dev, ...; see
# client/go/build-env.sh), and its checked-in generated code against planner.proto.
# Required, as Python is for its tests: scripts/setup installs them all, and a test that vanished
# on a machine without them would pass unseen.
find_program(VANTAGE_GO go REQUIRED)
find_program(VANTAGE_PROTOC_GEN_GO protoc-gen-go REQUIRED)
find_program(VANTAGE_PROTOC_GEN_GO_GRPC protoc-gen-go-grpc REQUIRED)
foreach(package google.golang.org/grpc/health/grpc_health_v1
                google.golang.org/genproto/googleapis/rpc/errdetails)
  if(NOT EXISTS /usr/share/gocode/src/${package})
    message(FATAL_ERROR "Debian's Go package ${package} is missing (scripts/setup installs it)")
  endif()
endforeach()

add_test(NAME go_client
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_go_tests.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/gowork)
# The first run compiles grpc-go and protobuf-go into the cache: 25 s on 2 cores, 3 s warm.
set_tests_properties(go_client PROPERTIES
  TIMEOUT 300
  ENVIRONMENT "VANTAGE_SERVER=$<TARGET_FILE:vantage-server>;GO=${VANTAGE_GO}")

add_test(NAME go_generated_code_is_current
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(go_generated_code_is_current PROPERTIES
  TIMEOUT 60
  ENVIRONMENT "PROTOC=$<TARGET_FILE:protobuf::protoc>")
