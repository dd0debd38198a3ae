# libFuzzer targets (clang only): configure with CMAKE_CXX_COMPILER=clang++ and INSHAPE_FUZZ=ON
# (`make fuzz` does). The library and the CLI parsers are instrumented with
# -fsanitize=fuzzer-no-link,address,undefined through INSHAPE_SANITIZE in the top-level list.
foreach(target fuzz_design_spec fuzz_velocity_csv fuzz_impulses fuzz_filter)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE inshape::inshape inshape_cli_core)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
