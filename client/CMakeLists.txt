add_subdirectory(python)
if(VANTAGE_BUILD_SERVER)
  add_subdirectory(sim)
endif()
