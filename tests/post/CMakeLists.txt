# tests/post: kelp-post (tools/kelp-post, tools/kelp_post/) on synthetic data with known
# answers, run by Debian's python3 (KELP_PYTHON) with the headless Agg backend.
set(KELP_POST_ENV "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_SOURCE_DIR}/tools")

foreach(name io spectrum metrics phase numbers convergence cli trade)
  add_test(NAME post.${name}
           COMMAND ${KELP_PYTHON} -m unittest -v test_${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(post.${name} PROPERTIES LABELS post ENVIRONMENT "${KELP_POST_ENV}")
endforeach()
set_tests_properties(post.cli PROPERTIES TIMEOUT 300)

# The field figures (sensu, vorticity, render) through the real `kelp sample`, the overlays
# (stokes, several spectra) and posture --measured, on synthetic runs with known fields.
if(TARGET kelp)
  add_test(NAME post.field_plots COMMAND ${KELP_PYTHON} -m unittest -v test_field_plots
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(post.field_plots PROPERTIES LABELS post TIMEOUT 600
                       ENVIRONMENT "${KELP_POST_ENV};KELP_BIN=$<TARGET_FILE:kelp>")
endif()

# Smoke test on a real run: kelp runs the dynamic cantilever case, kelp-post draws it.
if(TARGET kelp)
  add_test(NAME post.real_run_posture
           COMMAND ${KELP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/real_run_posture.py
                   $<TARGET_FILE:kelp> ${PROJECT_SOURCE_DIR}/xmlcases/cantilever_dynamic.xml
                   ${CMAKE_CURRENT_BINARY_DIR}/post_real_run ${PROJECT_SOURCE_DIR}/tools/kelp-post
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(post.real_run_posture PROPERTIES LABELS post ENVIRONMENT "${KELP_POST_ENV}"
                       TIMEOUT 900)
endif()
