find_package(benchmark REQUIRED)
add_executable(inshape_bench bench_shapers.cpp bench_design.cpp bench_filter.cpp)
target_link_libraries(inshape_bench PRIVATE inshape::inshape benchmark::benchmark_main)
# The automatic-n distribution over a grid of I and damping, against the multi-start (docs/performance.md).
add_executable(inshape_design_grid design_grid.cpp)
target_link_libraries(inshape_design_grid PRIVATE inshape::inshape)
