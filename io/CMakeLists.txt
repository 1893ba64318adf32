# kelp_io: HDF5 + XDMF + CSV run output (layout: docs/OUTPUT.md).
add_library(kelp_io
  run_output.cpp
  sph_output.cpp
  csv_table.cpp
  canopy_output.cpp
  durable_text.cpp
  sph_reader.cpp
  sample_output.cpp
  checkpoint.cpp
  nesting_record.cpp
)
kelp_module(kelp_io io)
target_include_directories(kelp_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(kelp_io PRIVATE ${HDF5_C_DEFINITIONS} KELP_VERSION="${PROJECT_VERSION}")
target_link_libraries(kelp_io PUBLIC Eigen3::Eigen PRIVATE kelp_warnings ${HDF5_C_LIBRARIES})
