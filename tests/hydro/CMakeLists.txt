# tests/hydro: reduced-order hydrodynamics (wave theory, flow fields, Morison load, the
# added-mass DAE rows, static reconfiguration and the Morison cases). Sized for < 60 s.
add_executable(test_hydro
  test_wave_theory.cpp
  test_wavemaker.cpp
  test_wave_analysis.cpp
  test_flow_field.cpp
  test_morison.cpp
  test_cases.cpp
)
target_link_libraries(test_hydro PRIVATE kelp_hydro kelp_app kelp_casefile GTest::gtest_main
                                         kelp_warnings)
target_compile_definitions(test_hydro PRIVATE KELP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_hydro PROPERTIES LABELS hydro DISCOVERY_TIMEOUT 60)
