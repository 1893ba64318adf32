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
# Generated canopies end to end (xmlcases/canopy_morison_current.xml against one stem alone,
# <canopy>.csv, kelp info, resume, a canopy of coupled Morison stems).
add_test(NAME tools.kelp_canopy_cli COMMAND ${KELP_PYTHON} -m unittest -v test_canopy_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_canopy_cli PROPERTIES LABELS tools TIMEOUT 300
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
# Every shipped case runs to its end: shortened to a few seconds each in the default suite, as
# shipped under the label validation (test_shipped_cases.py has the end times).
file(GLOB KELP_SHIPPED_CASES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/xmlcases/*.xml)
foreach(case_path ${KELP_SHIPPED_CASES})
  get_filename_component(case ${case_path} NAME_WE)
  foreach(mode short full)
    set(test_name tools.shipped_${mode}.${case})
    add_test(NAME ${test_name} COMMAND ${KELP_PYTHON} -m unittest -v test_shipped_cases
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set(labels tools)
    set(timeout 300)
    if(mode STREQUAL "full")
      set(labels validation)
      set(timeout 36000)
    endif()
    set_tests_properties(${test_name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout}
      ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;KELP_SOURCE_DIR=${PROJECT_SOURCE_DIR};KELP_SHIPPED_CASES=${mode};KELP_SHIPPED_CASE=${case};OMP_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endforeach()
# Hostile and extreme inputs end to end: outflow removal counted, non-regular and huge files,
# tiny dp, out of memory, huge names, a coupled stem outside the fluid.
add_test(NAME tools.kelp_reliability COMMAND ${KELP_PYTHON} -m unittest -v test_reliability
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_reliability PROPERTIES LABELS tools TIMEOUT 300
  ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;KELP_SOURCE_DIR=${PROJECT_SOURCE_DIR};KELP_SANITIZED=$<BOOL:${KELP_SANITIZE}>;PYTHONDONTWRITEBYTECODE=1")
# The hostile probe (hostile_probe.py): the malformed corpus and every shipped case's
# attributes set to extreme values; no input may hang, crash or get a vague message.
add_test(NAME tools.hostile_probe COMMAND ${KELP_PYTHON} hostile_probe.py $<TARGET_FILE:kelp>
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.hostile_probe PROPERTIES LABELS validation TIMEOUT 3600
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
# Checkpoint and resume end to end: a coupled tank killed (SIGKILL, SIGTERM) and resumed gives
# bitwise the uninterrupted run's output; a stem-only case within its tolerances; refused
# checkpoints (missing, another case, truncated, damaged).
add_test(NAME tools.kelp_checkpoint COMMAND ${KELP_PYTHON} -m unittest -v test_checkpoint_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.kelp_checkpoint PROPERTIES LABELS tools TIMEOUT 300
  ENVIRONMENT "KELP_BIN=$<TARGET_FILE:kelp>;KELP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
