include(GoogleTest)

add_subdirectory(core)
