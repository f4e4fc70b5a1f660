# A project outside the tree that uses the installed core library.
cmake_minimum_required(VERSION 3.25)
project(vantage_outside LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(vantage 0.1 REQUIRED)
add_executable(outside main.cc)
target_link_libraries(outside PRIVATE vantage::core)
