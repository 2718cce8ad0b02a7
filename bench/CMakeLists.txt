# Google Benchmark binaries over every registered allocator. Run pinned:
#   taskset -c 1 build/release/bench/allocator_latency --benchmark_min_time=0.2 --benchmark_out=out.json
add_executable(allocator_latency allocator_latency.cpp)
target_link_libraries(allocator_latency PRIVATE ftalloc::reference benchmark::benchmark)
