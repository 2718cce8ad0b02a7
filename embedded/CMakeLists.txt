# Bare-metal images for the MPS2 boards QEMU emulates (AN500: Cortex-M7, AN386: Cortex-M4F),
# with semihosting for output and the exit status (newlib's rdimon). ctest runs them under
# qemu-system-arm through CMAKE_CROSSCOMPILING_EMULATOR when it is installed.
add_library(ftalloc_mps2_startup OBJECT startup.c)
set(FTALLOC_MPS2_LINK_OPTIONS --specs=rdimon.specs -T ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld
    LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc)

add_executable(allocators_run allocators_run.cpp)
set_target_properties(allocators_run PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
target_link_libraries(allocators_run PRIVATE ftalloc::algorithms ftalloc_mps2_startup)
target_link_options(allocators_run PRIVATE ${FTALLOC_MPS2_LINK_OPTIONS})

find_program(FTALLOC_QEMU_ARM qemu-system-arm)
if(FTALLOC_QEMU_ARM)
  set(board $<IF:$<STREQUAL:${FTALLOC_ARM_CPU},cortex-m7>,mps2-an500,mps2-an386>)
  add_test(NAME embedded.${FTALLOC_ARM_CPU}.allocators_run
           COMMAND ${FTALLOC_QEMU_ARM} -M ${board} -nographic -monitor none -serial none
                   -semihosting-config enable=on,target=native -kernel $<TARGET_FILE:allocators_run>)
  set_tests_properties(embedded.${FTALLOC_ARM_CPU}.allocators_run PROPERTIES TIMEOUT 300)
else()
  message(STATUS "qemu-system-arm not found: the images are built, not run (scripts/setup.sh installs it)")
endif()
