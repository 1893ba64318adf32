# tests/flume: the numerical wave flume (damping zone, piston driver, the reference-wave flume
# against 2nd-order Stokes). The CI-size validation flume carries the label validation only
# (a list "flume;validation" would be split by gtest_discover_tests' PROPERTIES and lose the
# ENVIRONMENT setting).
add_executable(test_flume
  test_flume_units.cpp
  test_flume.cpp
  test_flume_mdbc_xml.cpp
  test_absorption.cpp
  test_wave_window.cpp
  test_canopy.cpp
  test_refined_flume.cpp
)
target_link_libraries(test_flume PRIVATE GTest::gtest_main kelp_sph kelp_hydro kelp_casefile
                      kelp_app kelp_warnings)
target_compile_definitions(test_flume PRIVATE KELP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_flume TEST_FILTER "-*Validation*" PROPERTIES LABELS flume
                     ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
gtest_discover_tests(test_flume TEST_FILTER "*Validation*" TEST_SUFFIX _validation
                     PROPERTIES LABELS validation ENVIRONMENT OMP_NUM_THREADS=1
                     DISCOVERY_TIMEOUT 60)
