# Command-line programs: kelp (the CLI over kelp_app; wave_report is `kelp waves`) and kelp-post.
add_library(kelp_tools wave_report.cpp)
kelp_module(kelp_tools tools)
target_link_libraries(kelp_tools PUBLIC kelp_casefile kelp_hydro PRIVATE kelp_warnings)

add_executable(kelp kelp_main.cpp)
target_link_libraries(kelp PRIVATE kelp_app kelp_tools kelp_warnings)

install(TARGETS kelp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS kelp-post DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY kelp_post DESTINATION ${CMAKE_INSTALL_DATADIR}/kelp/python
        FILES_MATCHING PATTERN "*.py")
