# tests/io: GoogleTest suite for the run output (HDF5 + XDMF + CSV), label "io".
add_executable(test_io test_run_output.cpp test_sph_output.cpp test_sph_reader.cpp
                       test_durable_text.cpp test_checkpoint.cpp test_canopy_output.cpp)
target_include_directories(test_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_io PRIVATE ${HDF5_C_DEFINITIONS})
target_link_libraries(test_io PRIVATE GTest::gtest_main kelp_io kelp_warnings ${HDF5_C_LIBRARIES})
gtest_discover_tests(test_io PROPERTIES LABELS io)
