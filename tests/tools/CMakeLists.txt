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
# `kelp sample` against synthetic fluid.h5 files with known fields (test_sample_cli.py).
add_test(NAME tools.kelp_sample COMMAND ${KELP_PYTHON} -m unittest -v test_sample_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_sample PROPERTIES LABELS tools TIMEOUT 300
  ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;PYTHONDONTWRITEBYTECODE=1")
