# tests/tools: end-to-end tests of the kelp command line (Debian's python3 + h5py).
add_test(NAME tools.kelp_cli COMMAND ${KELP_PYTHON} -m unittest -v test_kelp_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_cli PROPERTIES LABELS tools TIMEOUT 600
  ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;KELP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
