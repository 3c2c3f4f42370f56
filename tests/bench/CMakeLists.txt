# Google Benchmark micro-benchmarks (not CTest tests): spans of each primitive, the merges, and
# the CSG tree's Spans / FirstHit / Occluded on the benchmark scenes' shapes and on each operator,
# scalar and in packets per SIMD target.
#   cmake -DCSGRT_BUILD_BENCH=ON ... && cmake --build <dir> --target csgrt_bench
#   <dir>/tests/bench/csgrt_bench --benchmark_filter=Tree
# The whole-render comparison with POV-Ray is run_render_bench.py beside this file.
if(NOT CSGRT_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)
file(GLOB CSGRT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(csgrt_bench ${CSGRT_BENCH_SOURCES})
target_link_libraries(csgrt_bench PRIVATE csgrt::core csgrt_simd csgrt_packet benchmark::benchmark benchmark::benchmark_main
                      csgrt_warnings)
