# tests/tools: end-to-end tests of the kelp command line (Debian's python3 + h5py).
add_test(NAME tools.kelp_cli COMMAND ${KELP_PYTHON} -m unittest -v test_kelp_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_cli PROPERTIES LABELS tools TIMEOUT 600
  ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;KELP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
# SPH fluid scenes end to end (still tank, failure path, scene errors, kelp info).
add_test(NAME tools.kelp_fluid_cli COMMAND ${KELP_PYTHON} -m unittest -v test_fluid_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_fluid_cli PROPERTIES LABELS tools TIMEOUT 300
  ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;KELP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
# A stem coupled to the fluid from XML (xmlcases/hydrostatic_tank.xml): hydrostatic force,
# outputs, failure path.
add_test(NAME tools.kelp_coupled_cli COMMAND ${KELP_PYTHON} -m unittest -v test_coupled_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_coupled_cli PROPERTIES LABELS "tools;coupling" TIMEOUT 300
  ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;KELP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
# kelp sweep end to end: combinations, metrics against the files, a killed sweep resumed,
# bad --vary values.
add_test(NAME tools.kelp_sweep COMMAND ${KELP_PYTHON} -m unittest -v test_sweep_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_sweep PROPERTIES LABELS tools TIMEOUT 600
  ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;KELP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
# kelp sweep's combinations and metric extractors on synthetic run files (GoogleTest).
add_executable(test_sweep_metrics test_sweep_metrics.cpp)
target_link_libraries(test_sweep_metrics PRIVATE GTest::gtest_main kelp_sweep kelp_warnings)
gtest_discover_tests(test_sweep_metrics PROPERTIES LABELS tools)
# `kelp sample` against synthetic fluid.h5 files with known fields (test_sample_cli.py).
add_test(NAME tools.kelp_sample COMMAND ${KELP_PYTHON} -m unittest -v test_sample_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_sample PROPERTIES LABELS tools TIMEOUT 300
  ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;PYTHONDONTWRITEBYTECODE=1")
