# Command-line programs: kelp (run a case) and the kelp-post post-processing tool.
add_library(kelp_app run_driver.cpp sph_driver.cpp wave_report.cpp)
target_include_directories(kelp_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kelp_app PUBLIC kelp_multibody kelp_hydro kelp_casefile kelp_io kelp_sph kelp_coupling PRIVATE kelp_warnings)

# kelp sweep: child runs of the kelp binary, measured, and the metrics over their outputs.
add_library(kelp_sweep sweep.cpp sweep_metrics.cpp)
target_include_directories(kelp_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(kelp_sweep SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(kelp_sweep PRIVATE ${HDF5_C_DEFINITIONS})
target_link_libraries(kelp_sweep PUBLIC kelp_casefile kelp_hydro PRIVATE kelp_warnings ${HDF5_C_LIBRARIES})

add_executable(kelp kelp_main.cpp)
target_link_libraries(kelp PRIVATE kelp_app kelp_sweep kelp_warnings)
