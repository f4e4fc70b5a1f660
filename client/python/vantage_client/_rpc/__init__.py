"""google.rpc's Status and error details, generated at build time from Debian's copy of the
googleapis protos (status_pb2, error_details_pb2; they import only google.protobuf).

vantage_client.errors uses these only when googleapis-common-protos (google.rpc) is not
installed, so that the two never register the same descriptors twice."""
