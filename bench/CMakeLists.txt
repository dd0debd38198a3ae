find_package(benchmark REQUIRED)
add_executable(inshape_bench bench_shapers.cpp bench_design.cpp bench_filter.cpp)
target_link_libraries(inshape_bench PRIVATE inshape::inshape benchmark::benchmark_main)
