# Benchmarks (not tests): throughput figures recorded in bench/RESULTS.md.
add_executable(bench_chain_advance chain_advance.cpp)
target_link_libraries(bench_chain_advance PRIVATE kelp_multibody kelp_warnings)
add_executable(bench_sph_dambreak sph_dambreak.cpp)
target_link_libraries(bench_sph_dambreak PRIVATE kelp_sph kelp_warnings)
