# A downstream C99 project: finds the installed ftalloc and allocates through ftalloc::c alone
# (no C++ compiler is enabled), then loads the plugin given as its argument.
cmake_minimum_required(VERSION 3.25)
project(ftalloc_c_consumer LANGUAGES C)
find_package(ftalloc 0.1 REQUIRED)
add_executable(c_consumer main.c)
set_target_properties(c_consumer PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(c_consumer PRIVATE ftalloc::c m)
