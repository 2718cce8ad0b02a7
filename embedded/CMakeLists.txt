# Bare-metal images for the MPS2 boards QEMU emulates (AN500: Cortex-M7, AN386: Cortex-M4F),
# with semihosting for output and the exit status (newlib's rdimon). One image per built-in
# allocator (measure_allocator.cpp), linking that allocator alone, plus the harness without an
# allocator; ctest runs each under qemu-system-arm when it is installed and judges its answers
# and measurements on the host (image_run.py), then tabulates them (deployment.py).
add_library(ftalloc_mps2_platform OBJECT startup.c new_delete.cpp target_probe.cpp problem_record.cpp)
target_link_libraries(ftalloc_mps2_platform PRIVATE ftalloc::algorithms)
set(FTALLOC_MPS2_LINK_OPTIONS --specs=rdimon.specs -T ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld
    LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=memalign,--wrap=aligned_alloc)

# The allocators of builtin_allocators.h, counted from its FTALLOC_BUILTIN lines.
file(STRINGS ${PROJECT_SOURCE_DIR}/algorithms/src/core/builtin_allocators.h builtin_lines
     REGEX "^FTALLOC_BUILTIN(_CONFIGURED)?\\([0-9]+,")
list(LENGTH builtin_lines builtin_count)
math(EXPR last_builtin "${builtin_count} - 1")

set(image_targets "")
foreach(index RANGE -1 ${last_builtin})
  if(index EQUAL -1)
    set(image allocator_none)
  else()
    set(image allocator_${index})
  endif()
  add_executable(${image} measure_allocator.cpp)
  set_target_properties(${image} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
  target_compile_definitions(${image} PRIVATE FTALLOC_BUILTIN_INDEX=${index})
  target_include_directories(${image} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${image} PRIVATE ftalloc::algorithms_internal ftalloc_mps2_platform)
  target_link_options(${image} PRIVATE ${FTALLOC_MPS2_LINK_OPTIONS})
  list(APPEND image_targets ${image})
endforeach()

find_program(FTALLOC_QEMU_ARM qemu-system-arm)
find_program(FTALLOC_ARM_SIZE arm-none-eabi-size)
if(NOT FTALLOC_QEMU_ARM OR NOT FTALLOC_ARM_SIZE)
  message(STATUS "qemu-system-arm or arm-none-eabi-size not found: the images are built, not run"
                 " (scripts/setup.sh installs them)")
  return()
endif()
set(board $<IF:$<STREQUAL:${FTALLOC_ARM_CPU},cortex-m7>,mps2-an500,mps2-an386>)
set(results ${CMAKE_CURRENT_BINARY_DIR}/results)
set(run_image /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/image_run.py
    --qemu ${FTALLOC_QEMU_ARM} --board ${board} --size ${FTALLOC_ARM_SIZE}
    --answers ${CMAKE_CURRENT_SOURCE_DIR}/problem_set/host_answers.txt)
add_test(NAME embedded.${FTALLOC_ARM_CPU}.harness
         COMMAND ${run_image} --image $<TARGET_FILE:allocator_none> --out ${results}/none.json)
set_tests_properties(embedded.${FTALLOC_ARM_CPU}.harness PROPERTIES FIXTURES_SETUP embedded_harness TIMEOUT 120)
foreach(index RANGE 0 ${last_builtin})
  set(test embedded.${FTALLOC_ARM_CPU}.allocator_${index})
  add_test(NAME ${test} COMMAND ${run_image} --image $<TARGET_FILE:allocator_${index}>
                                --harness ${results}/none.json --out ${results}/${index}.json)
  set_tests_properties(${test} PROPERTIES FIXTURES_REQUIRED embedded_harness FIXTURES_SETUP embedded_images TIMEOUT 300)
endforeach()
# The table of every image (Markdown on standard output, JSON for the report and the gate).
add_test(NAME embedded.${FTALLOC_ARM_CPU}.deployment
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deployment.py table --target ${FTALLOC_ARM_CPU}
                 --results ${results} --out ${CMAKE_CURRENT_BINARY_DIR}/deployment.json
                 --gate-run ${CMAKE_CURRENT_BINARY_DIR}/gate_run.json)
set_tests_properties(embedded.${FTALLOC_ARM_CPU}.deployment PROPERTIES
                     FIXTURES_REQUIRED embedded_images FIXTURES_SETUP embedded_table TIMEOUT 60)
# The Cortex-M7's instructions per solve are counters of the regression gate (bench/README.md).
if(FTALLOC_ARM_CPU STREQUAL "cortex-m7")
  add_test(NAME embedded.cortex-m7.gate
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/regression_gate.py compare
                   ${PROJECT_SOURCE_DIR}/data/baselines/cortex_m7_gate.json ${CMAKE_CURRENT_BINARY_DIR}/gate_run.json
                   --ratios skip --ratio-summary skip --max-rows 60)
  set_tests_properties(embedded.cortex-m7.gate PROPERTIES FIXTURES_REQUIRED embedded_table)
endif()
