# Benchmarks (not tests): throughput figures recorded in bench/RESULTS.md.
add_executable(bench_chain_advance chain_advance.cpp)
target_link_libraries(bench_chain_advance PRIVATE kelp_multibody kelp_warnings)
