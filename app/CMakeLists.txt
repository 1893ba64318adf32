# app/: kelp_app, the application layer: a case's scene assembled (stems, fluid, coupled
# stems) and run by the one run loop (docs/ARCHITECTURE.md).
add_library(kelp_app
  run_loop.cpp
  stem_chain.cpp
  stem_run.cpp
  fluid_scene.cpp
  fluid_run.cpp
  fluid_info.cpp
  field_sample.cpp
)
target_include_directories(kelp_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kelp_app PUBLIC kelp_multibody kelp_hydro kelp_casefile kelp_io kelp_sph kelp_coupling PRIVATE kelp_warnings)
