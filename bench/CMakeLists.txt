# Benchmarks, the callgrind workload, the control-loop mode and the CI regression gate
# (bench/README.md has every command).
set(FTALLOC_SYSTEM_PYTHON /usr/bin/python3)

# What every benchmark binary shares: problem sets, baselines, the census, the slowdown switch.
add_library(ftalloc_bench_support STATIC
  support/problem_families.cpp support/baselines.cpp support/bench_allocator.cpp support/cycle_census.cpp)
target_include_directories(ftalloc_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(ftalloc_bench_support PUBLIC ftalloc::reference ftalloc::plugin_host ftalloc_allocation_counter)

#   taskset -c 1 build/release/bench/allocator_latency --benchmark_min_time=0.2 --benchmark_out=out.json
add_executable(allocator_latency allocator_latency.cpp)
target_link_libraries(allocator_latency PRIVATE ftalloc_bench_support benchmark::benchmark)

# The fixed workload whose instruction counts (callgrind) the gate holds to 2 %.
add_executable(allocator_instructions allocator_instructions.cpp)
target_link_libraries(allocator_instructions PRIVATE ftalloc_bench_support)

# float32 active sets against double on the same sets: agreement, iterations (bench/README.md).
add_executable(float_agreement float_agreement.cpp)
target_link_libraries(float_agreement PRIVATE ftalloc_bench_support)

# Every allocator's answers hashed bit for bit: a refactoring's proof of no change (bench/README.md).
add_executable(answer_digest answer_digest.cpp)
target_link_libraries(answer_digest PRIVATE ftalloc_bench_support CLI11::CLI11)

# The QEMU images' problem set and the host build's answers to it (embedded/README.md); the
# test fails when the committed files are not what this build writes.
add_executable(embedded_problem_set embedded_problem_set.cpp ${PROJECT_SOURCE_DIR}/embedded/problem_record.cpp)
target_include_directories(embedded_problem_set PRIVATE ${PROJECT_SOURCE_DIR}/embedded)
target_link_libraries(embedded_problem_set PRIVATE ftalloc_bench_support)
if(FTALLOC_BUILD_TESTS)
  add_test(NAME bench.embedded_problem_set_is_current
    COMMAND ${FTALLOC_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/embedded/answers.py host-check
            --tool $<TARGET_FILE:embedded_problem_set> --committed ${PROJECT_SOURCE_DIR}/embedded/problem_set)
  set_tests_properties(bench.embedded_problem_set_is_current PROPERTIES TIMEOUT 300)
  # The images' judgements (answers, soundness, heap, the Cortex-M7 gate) each fail when they should.
  add_test(NAME bench.embedded_scripts COMMAND ${FTALLOC_SYSTEM_PYTHON} -m unittest -v test_embedded_scripts
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/embedded/tests)
endif()

# Answers of allocators against a reference on the same sets (bench/peer_table.py's agreement).
add_executable(allocator_agreement allocator_agreement.cpp)
target_link_libraries(allocator_agreement PRIVATE ftalloc_bench_support CLI11::CLI11)

# The control-loop mode: fixed-rate allocation pinned on one core, background load on another.
add_executable(allocator_control_loop control_loop.cpp)
target_link_libraries(allocator_control_loop PRIVATE ftalloc_bench_support)

# The regression gate in ctest (bench/README.md, "In CI"). The gate's logic runs everywhere; the
# measured tests only in an optimised, unsanitised build, and only with valgrind.
if(FTALLOC_BUILD_TESTS AND NOT FTALLOC_SANITIZE)
  add_test(NAME bench.gate_logic
    COMMAND ${FTALLOC_SYSTEM_PYTHON} -m unittest -v regression_gate_test
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(bench.gate_logic PROPERTIES LABELS "gate")
  add_test(NAME bench.control_loop_smoke
    COMMAND ${FTALLOC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/control_loop_smoke.py
            $<TARGET_FILE:allocator_control_loop>)
  add_test(NAME bench.agreement_smoke
    COMMAND ${FTALLOC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/agreement_smoke.py
            $<TARGET_FILE:allocator_agreement>)

  # Every allocator's answers, bit for bit, against the recorded digest: a change of any answer
  # fails here and names the (set, allocator); re-record with --out when the change is meant
  # (bench/README.md, "Answer digest"). Release only: the answers are those of -O3.
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    add_test(NAME bench.answer_digest
      COMMAND answer_digest --against ${PROJECT_SOURCE_DIR}/data/baselines/answer_digest.json)
    set_tests_properties(bench.answer_digest PROPERTIES LABELS "digest" TIMEOUT 300)
  endif()

  find_program(FTALLOC_VALGRIND valgrind)
  if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
    message(STATUS "bench: regression gate tests need CMAKE_BUILD_TYPE=Release; not added")
  elseif(NOT FTALLOC_VALGRIND)
    message(STATUS "bench: valgrind not found; regression gate tests not added")
  else()
    set(gate ${CMAKE_CURRENT_SOURCE_DIR}/regression_gate.py)
    set(gate_run ${CMAKE_CURRENT_BINARY_DIR}/gate_run.json)
    # One short measurement (latency + callgrind) shared by the two comparisons. Run alone, so
    # that no other test's load lands in its timings.
    add_test(NAME bench.gate.measure
      COMMAND ${FTALLOC_SYSTEM_PYTHON} ${gate} measure --build ${CMAKE_BINARY_DIR} --out ${gate_run})
    set_tests_properties(bench.gate.measure PROPERTIES
      FIXTURES_SETUP bench_gate_run RUN_SERIAL TRUE TIMEOUT 400 LABELS "gate")
    # Gating: instructions, iterations, allocations may not grow by more than 2 %.
    add_test(NAME bench.gate.deterministic
      COMMAND ${FTALLOC_SYSTEM_PYTHON} ${gate} compare ${PROJECT_SOURCE_DIR}/data/baselines/bench_gate.json
              ${gate_run} --ratios skip --ratio-summary skip --max-rows 60)
    # Gating on the per-allocator geometric mean of the median ratios (+25 %); every single
    # benchmark's p50/p99 ratio is reported, not gated (a shared 2-core machine moves them by 2×).
    add_test(NAME bench.gate.timing
      COMMAND ${FTALLOC_SYSTEM_PYTHON} ${gate} compare ${PROJECT_SOURCE_DIR}/data/baselines/bench_gate.json
              ${gate_run} --deterministic skip --ratios report --ratio-summary gate --max-rows 60)
    set_tests_properties(bench.gate.deterministic PROPERTIES FIXTURES_REQUIRED bench_gate_run LABELS "gate")
    set_tests_properties(bench.gate.timing PROPERTIES FIXTURES_REQUIRED bench_gate_run LABELS "gate;timing")
    # The gate must catch a deliberate slowdown (an extra solve per cycle).
    add_test(NAME bench.gate.catches_extra_solve
      COMMAND ${FTALLOC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/gate_catches_slowdown.py
              --build ${CMAKE_BINARY_DIR})
    set_tests_properties(bench.gate.catches_extra_solve PROPERTIES
      ENVIRONMENT "FTALLOC_BENCH_SLOWDOWN=extra-solve" RUN_SERIAL TRUE TIMEOUT 400 LABELS "gate")
  endif()
endif()
