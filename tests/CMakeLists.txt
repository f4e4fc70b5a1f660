include(GoogleTest)

add_subdirectory(core)
if(VANTAGE_BUILD_SERVER)
  add_subdirectory(server)
endif()
