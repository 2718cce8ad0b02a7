# A downstream project: finds the installed ftalloc and allocates one cycle with it.
cmake_minimum_required(VERSION 3.25)
project(ftalloc_consumer LANGUAGES CXX)
find_package(ftalloc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ftalloc::algorithms)
