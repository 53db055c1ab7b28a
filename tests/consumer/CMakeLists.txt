# Another project using the installed graspforce through its CMake package.
cmake_minimum_required(VERSION 3.16)
project(graspforce_consumer LANGUAGES C CXX)

find_package(graspforce 0.1 REQUIRED)

add_executable(consumer_shared main.c)
target_link_libraries(consumer_shared PRIVATE graspforce::graspforce)
add_executable(consumer_static main.c)
target_link_libraries(consumer_static PRIVATE graspforce::graspforce_static)
add_executable(consumer_cxx main.cpp)
set_target_properties(consumer_cxx PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_link_libraries(consumer_cxx PRIVATE graspforce::graspforce)
