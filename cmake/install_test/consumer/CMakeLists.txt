# A downstream project: finds the installed ftalloc and allocates with it. With
# CONSUMER_NATIVE_ASAN it is built as an application tuned for its machine would be,
# -march=native, and under ASan+UBSan, which catch a heap block freed by the wrong allocator; a
# flag the compiler lacks is left out (the default-flags build of the test still runs).
cmake_minimum_required(VERSION 3.25)
project(ftalloc_consumer LANGUAGES CXX)
option(CONSUMER_NATIVE_ASAN "Build with -march=native under AddressSanitizer and UBSan" OFF)
find_package(ftalloc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ftalloc::algorithms)
if(CONSUMER_NATIVE_ASAN)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native CONSUMER_HAS_MARCH_NATIVE)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=address,undefined)
  check_cxx_compiler_flag(-fsanitize=address,undefined CONSUMER_HAS_SANITIZERS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(CONSUMER_HAS_MARCH_NATIVE)
    target_compile_options(consumer PRIVATE -march=native)
  else()
    message(STATUS "consumer: the compiler has no -march=native; built without it")
  endif()
  if(CONSUMER_HAS_SANITIZERS)
    target_compile_options(consumer PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                            -fno-sanitize-recover=all)
    target_link_options(consumer PRIVATE -fsanitize=address,undefined)
  else()
    message(STATUS "consumer: the compiler has no -fsanitize=address,undefined; built without it")
  endif()
endif()
