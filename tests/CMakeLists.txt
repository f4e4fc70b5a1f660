include(GoogleTest)

add_subdirectory(core)
if(VANTAGE_BUILD_SERVER)
  add_subdirectory(server)
  if(VANTAGE_BUILD_CLIENT)
    add_subdirectory(python)
  endif()
endif()
