# kelp test suites (GoogleTest + Python), registered with ctest and labelled by area.
include(GoogleTest)
set(KELP_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_subdirectory(multibody)
add_subdirectory(casefile)
add_subdirectory(io)
add_subdirectory(post)
