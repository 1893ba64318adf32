# sph/: kelp_sph, the weakly-compressible SPH fluid solver (programmatic API; see docs/SPH.md).
add_library(kelp_sph
  neighbour_grid.cpp
  model.cpp
  interaction.cpp
  time_step.cpp
  guards.cpp
  simulation.cpp
  geometry.cpp
  damping_zone.cpp
  vegetation_zone.cpp
  wave_window.cpp
  window_target.cpp
  wavemaker_driver.cpp
  wave_flume.cpp
  mdbc.cpp
  sps.cpp
  field_sampler.cpp
  refinement.cpp
  gauges.cpp
  scene.cpp
)
kelp_module(kelp_sph sph)
target_link_libraries(kelp_sph PUBLIC kelp_hydro Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE kelp_warnings)
# The interaction loops call sqrt on r^2 >= 0 and select between branch values; without errno
# handling and with non-trapping math (no effect on results) they vectorise
# (portable: no instruction-set flags).
set_source_files_properties(interaction.cpp sps.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
