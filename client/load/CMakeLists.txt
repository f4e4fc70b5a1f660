add_executable(vantage-load main.cc)
target_link_libraries(vantage-load PRIVATE vantage::sim vantage::wire CLI11::CLI11)
vantage_target_options(vantage-load)
