# ctest driver: cmake --install the build into a fresh prefix, then configure, build and run
# the consumer project against it with find_package(ftalloc): once with the default flags and
# once with -march=native under ASan+UBSan (consumer/CMakeLists.txt), which a library and
# consumer disagreeing on Eigen's alignment fail.
# Then the C consumer (c_consumer/): C99 against ftalloc::c alone, loading the test plugin.
# Then the test kit's example (examples/my_allocator): a plugin built against the installed
# package, its ctest running the installed suites and benchmarks on it.
# Inputs: -DBUILD_DIR -DWORK_DIR -DCONSUMER_DIR -DC_CONSUMER_DIR -DEXAMPLE_DIR -DGENERATOR
# -DCXX_COMPILER -DC_COMPILER -DPLUGIN -DKIT (the kit installed: FTALLOC_BUILD_BENCHMARKS)
file(REMOVE_RECURSE "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(result)
    message(FATAL_ERROR "failed: ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
if(NOT EXISTS "${WORK_DIR}/prefix/lib/cmake/ftalloc/ftallocConfig.cmake")
  message(FATAL_ERROR "ftallocConfig.cmake was not installed")
endif()
foreach(native_asan OFF ON)
  set(build "${WORK_DIR}/build-native-asan-${native_asan}")
  run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${build}" -G "${GENERATOR}"
      "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix"
      -DCMAKE_BUILD_TYPE=Release -DCONSUMER_NATIVE_ASAN=${native_asan})
  run(${CMAKE_COMMAND} --build "${build}")
  run(${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 "${build}/consumer")
endforeach()
set(build "${WORK_DIR}/build-c")
run(${CMAKE_COMMAND} -S "${C_CONSUMER_DIR}" -B "${build}" -G "${GENERATOR}" "-DCMAKE_C_COMPILER=${C_COMPILER}"
    "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix" -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${build}")
run("${build}/c_consumer" "${PLUGIN}")
if(NOT KIT)  # the kit is installed with the benchmarks
  return()
endif()
set(build "${WORK_DIR}/build-example")
run(${CMAKE_COMMAND} -S "${EXAMPLE_DIR}" -B "${build}" -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix" -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${build}")
get_filename_component(cmake_bin "${CMAKE_COMMAND}" DIRECTORY)
run("${cmake_bin}/ctest" --test-dir "${build}" --output-on-failure)
