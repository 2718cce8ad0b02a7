# Cross build for Cortex-M with Debian's gcc-arm-none-eabi and libstdc++-arm-none-eabi-newlib
# (the cortex-m7 and cortex-m4 presets, embedded/README.md). FTALLOC_ARM_CPU picks the core:
#   cortex-m7  -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard     (double-precision FPU)
#   cortex-m4  -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard  (single-precision FPU)
# No exceptions, no RTTI: a failed allocation ends the program in operator new.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no startup code in a configure check
set(FTALLOC_ARM_CPU "cortex-m7" CACHE STRING "The Cortex-M core: cortex-m7 or cortex-m4")
if(FTALLOC_ARM_CPU STREQUAL "cortex-m7")
  set(_ftalloc_cpu_flags "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
elseif(FTALLOC_ARM_CPU STREQUAL "cortex-m4")
  set(_ftalloc_cpu_flags "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb")
else()
  message(FATAL_ERROR "FTALLOC_ARM_CPU: '${FTALLOC_ARM_CPU}' is not cortex-m7 or cortex-m4")
endif()
set(CMAKE_C_FLAGS_INIT "${_ftalloc_cpu_flags} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${_ftalloc_cpu_flags} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_ftalloc_cpu_flags} -Wl,--gc-sections")
# Host headers (Eigen is header-only); libraries and programs from the cross toolchain only.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
