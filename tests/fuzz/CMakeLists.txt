# tests/fuzz: the libFuzzer harness of the case loader and of --set (KELP_FUZZ=ON, clang only).
# Seeds: tests/fuzz/seeds (cases with #set lines), the shipped cases and the malformed corpus;
# what the fuzzer finds goes to the build directory. ctest -L fuzz runs it for 60 s.
add_executable(fuzz_case_loader fuzz_case_loader.cpp)
target_compile_options(fuzz_case_loader PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_case_loader PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_case_loader PRIVATE kelp_casefile kelp_warnings)
set(KELP_FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus)
file(MAKE_DIRECTORY ${KELP_FUZZ_CORPUS})
add_test(NAME fuzz.case_loader
         COMMAND fuzz_case_loader -max_total_time=60 -timeout=10 -rss_limit_mb=4096
                 -max_len=65536 -dict=${CMAKE_CURRENT_SOURCE_DIR}/kelp.dict ${KELP_FUZZ_CORPUS}
                 ${CMAKE_CURRENT_SOURCE_DIR}/seeds ${PROJECT_SOURCE_DIR}/xmlcases
                 ${KELP_TEST_DATA}/xml_errors)
set_tests_properties(fuzz.case_loader PROPERTIES LABELS fuzz TIMEOUT 300)
