# tests/casefile: the XML case-file layer (schema, parser, error messages, --set, FORMAT.md).
add_executable(test_casefile
  test_valid.cpp
  test_errors.cpp
  test_overrides.cpp
  test_reference.cpp
  test_hydrodynamics.cpp
  test_fluid.cpp
  test_coupled_stem.cpp
  test_wavemaker_xml.cpp
  test_option_words.cpp
  test_wave_window_xml.cpp
  test_vegetation_zone_xml.cpp
  test_canopy_xml.cpp
)
target_link_libraries(test_casefile PRIVATE kelp_casefile kelp_coupling kelp_warnings GTest::gtest_main)
target_compile_definitions(test_casefile PRIVATE
  KELP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KELP_XML_ERRORS_DIR="${KELP_TEST_DATA}/xml_errors")
gtest_discover_tests(test_casefile PROPERTIES LABELS casefile)
