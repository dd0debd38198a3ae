find_package(benchmark REQUIRED)
add_executable(inshape_bench bench_shapers.cpp bench_design.cpp bench_filter.cpp)
target_link_libraries(inshape_bench PRIVATE inshape::inshape benchmark::benchmark_main)

# The operator-input study: writes its tables into docs/operator-input.md (`make operator-study`).
add_executable(inshape_operator_study operator_study.cpp)
target_link_libraries(inshape_operator_study PRIVATE inshape::inshape fmt::fmt)
target_include_directories(inshape_operator_study PRIVATE ${PROJECT_SOURCE_DIR}/tests)
