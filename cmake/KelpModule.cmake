# kelp_module(TARGET NAME): one kelp library. Its headers are included as "<folder>/x.hpp"
# from the source tree, or from <prefix>/include/kelp once installed; it is installed and
# exported as kelp::NAME (find_package(kelp), cmake/kelpConfig.cmake.in).
include(GNUInstallDirs)
function(kelp_module target name)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kelp>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT kelpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kelp/${folder}
          FILES_MATCHING PATTERN "*.hpp")
endfunction()
