# Command-line programs: kelp (the CLI over kelp_app; wave_report is `kelp waves`) and kelp-post.
add_library(kelp_tools wave_report.cpp)
target_include_directories(kelp_tools PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kelp_tools PUBLIC kelp_casefile kelp_hydro PRIVATE kelp_warnings)

add_executable(kelp kelp_main.cpp)
target_link_libraries(kelp PRIVATE kelp_app kelp_tools kelp_warnings)
