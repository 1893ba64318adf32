# tests/multibody: physics regression suite of the stem chain (beam theory, elastica, energy,
# extremes, Jacobian band, coupling interface). Sized to run in well under 4 min on one core.
add_executable(test_multibody
  test_static.cpp
  test_dynamic.cpp
  test_large_deflection.cpp
  test_conservation.cpp
  test_extremes.cpp
  test_structure.cpp
  test_interface.cpp
)
target_link_libraries(test_multibody PRIVATE GTest::gtest_main kelp_multibody kelp_warnings)
gtest_discover_tests(test_multibody PROPERTIES LABELS multibody DISCOVERY_TIMEOUT 60)
