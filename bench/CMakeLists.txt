# Benchmarks (not tests): throughput figures recorded in bench/RESULTS.md.
add_executable(bench_chain_advance chain_advance.cpp)
target_link_libraries(bench_chain_advance PRIVATE kelp_multibody kelp_warnings)
add_executable(bench_sph_dambreak sph_dambreak.cpp)
target_link_libraries(bench_sph_dambreak PRIVATE kelp_casefile kelp_sph kelp_warnings)
target_compile_definitions(bench_sph_dambreak
                           PRIVATE KELP_BENCH_DEFAULT_CASE="${PROJECT_SOURCE_DIR}/bench/dambreak3d.xml")
add_executable(bench_coupled_step coupled_step.cpp)
target_link_libraries(bench_coupled_step PRIVATE kelp_coupling kelp_warnings)
add_executable(bench_sph_flume sph_flume.cpp)
target_include_directories(bench_sph_flume PRIVATE ${PROJECT_SOURCE_DIR}/tests/flume)
target_link_libraries(bench_sph_flume PRIVATE kelp_sph kelp_hydro kelp_warnings)
