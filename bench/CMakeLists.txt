find_package(benchmark REQUIRED)
add_executable(inshape_bench bench_shapers.cpp bench_design.cpp bench_filter.cpp)
target_link_libraries(inshape_bench PRIVATE inshape::inshape benchmark::benchmark_main)

# The operator-input study: writes its tables into docs/operator-input.md (`make operator-study`).
add_executable(inshape_operator_study operator_study.cpp)
target_link_libraries(inshape_operator_study PRIVATE inshape::inshape fmt::fmt)
target_include_directories(inshape_operator_study PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# Issue 14: the exported C filter against the C++ filter and the C API (same configuration).
if(INSHAPE_BUILD_CLI)
  enable_language(C)
  set(bench_export_dir ${CMAKE_CURRENT_BINARY_DIR}/export)
  add_custom_command(OUTPUT ${bench_export_dir}/bench_crane.c ${bench_export_dir}/bench_crane.h
                     COMMAND inshape_cli export --format c --name bench_crane --accel-shaper zv --decel-shaper zv-zo
                             --cable-length 5 --sample-time 0.004 --output ${bench_export_dir}
                     DEPENDS inshape_cli VERBATIM)
  add_executable(inshape_bench_export bench_export.cpp ${bench_export_dir}/bench_crane.c)
  set_source_files_properties(${bench_export_dir}/bench_crane.c PROPERTIES COMPILE_OPTIONS "-std=c99;-O2")
  target_include_directories(inshape_bench_export PRIVATE ${bench_export_dir})
  target_link_libraries(inshape_bench_export PRIVATE inshape::inshape benchmark::benchmark_main)
endif()
# The automatic-n distribution over a grid of I and damping, against the multi-start (docs/performance.md).
add_executable(inshape_design_grid design_grid.cpp)
target_link_libraries(inshape_design_grid PRIVATE inshape::inshape)
