# tests/sph: SPH solver suite (kernels, neighbour search, guards, schemes, still water, dam
# break). Sized for CI: well under 90 s in total in Release on one core.
add_executable(test_sph
  test_kernel.cpp
  test_neighbours.cpp
  test_guards.cpp
  test_schemes.cpp
  test_still_water.cpp
  test_dam_break.cpp
  test_mdbc.cpp
  test_interaction.cpp
  test_still_water3d.cpp
  test_sps.cpp
  test_vegetation_zone.cpp
  test_refinement.cpp
)
target_link_libraries(test_sph PRIVATE GTest::gtest_main kelp_sph kelp_warnings)
target_compile_definitions(test_sph PRIVATE KELP_SPH_TEST_DATA="${KELP_TEST_DATA}/sph")
# One OpenMP thread per test (ctest runs tests in parallel); the thread-count test sets its own.
gtest_discover_tests(test_sph PROPERTIES LABELS sph ENVIRONMENT OMP_NUM_THREADS=1
                     DISCOVERY_TIMEOUT 60)

# The SPH front end: gauges, the XML scene builder (sph/scene.*), label "sph".
add_executable(test_sph_front test_gauges.cpp test_field_sampler.cpp test_scene.cpp)
target_link_libraries(test_sph_front PRIVATE GTest::gtest_main kelp_sph kelp_casefile kelp_app kelp_warnings)
target_compile_definitions(test_sph_front PRIVATE KELP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_sph_front PROPERTIES LABELS sph ENVIRONMENT OMP_NUM_THREADS=1
                     DISCOVERY_TIMEOUT 60)

# Validation runs (minutes, label "validation" only, excluded from the default suite): the
# Lobovsky 2014 dam break and the dam-break surge-front convergence (test_lobovsky.cpp).
add_executable(test_sph_validation test_lobovsky.cpp test_refinement_validation.cpp)
target_link_libraries(test_sph_validation PRIVATE GTest::gtest_main kelp_sph kelp_warnings)
target_compile_definitions(test_sph_validation PRIVATE KELP_SPH_TEST_DATA="${KELP_TEST_DATA}/sph")
gtest_discover_tests(test_sph_validation PROPERTIES LABELS validation ENVIRONMENT OMP_NUM_THREADS=1
                     DISCOVERY_TIMEOUT 60 TIMEOUT 900)
