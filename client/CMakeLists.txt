# Clients of the service: they use the wire library, never server code.
add_subdirectory(python)
add_subdirectory(sim)
add_subdirectory(load)
