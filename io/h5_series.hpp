// Extendible float64 series for kelp_io's HDF5 files: datasets of shape (frames, row...) that
// grow one frame at a time along the first axis. Private to kelp_io.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "io/h5_handle.hpp"

namespace kelp::io::h5 {

constexpr hsize_t kChunkFrames = 64;                // frames per chunk, at most
constexpr std::size_t kMaxChunkBytes = 512 * 1024;  // stays under HDF5's 1 MiB chunk cache

// An empty float64 dataset of shape (0, row...) extendible along the first axis; deflate > 0:
// its chunks byte-shuffled and compressed at that zlib level (1-9).
inline Dataset create_series(hid_t group, const char* name, const std::vector<hsize_t>& row,
                             const std::string& where, unsigned deflate = 0) {
  const std::string what = "creating dataset " + where;
  const int rank = static_cast<int>(row.size()) + 1;
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{0};
  std::size_t row_bytes = sizeof(double);
  for (const hsize_t d : row) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(d);
    row_bytes *= static_cast<std::size_t>(d);
  }
  chunk[0] = std::clamp<hsize_t>(static_cast<hsize_t>(kMaxChunkBytes / row_bytes), 1, kChunkFrames);
  Space space(check_id(H5Screate_simple(rank, dims.data(), maxdims.data()), what));
  Plist dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), what));
  check(H5Pset_chunk(dcpl.get(), rank, chunk.data()), what);
  if (deflate > 0) {
    check(H5Pset_shuffle(dcpl.get()), what);
    check(H5Pset_deflate(dcpl.get(), deflate), what);
  }
  return Dataset(check_id(
      H5Dcreate2(group, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      what));
}

// Writes one row into an already extended dataset at index `frame`.
inline void write_row(hid_t ds, hsize_t frame, const std::vector<hsize_t>& row, const double* data,
                      const std::string& where) {
  const std::string what = "writing frame to " + where;
  const int rank = static_cast<int>(row.size()) + 1;
  std::vector<hsize_t> start(static_cast<std::size_t>(rank), 0), count{1};
  start[0] = frame;
  count.insert(count.end(), row.begin(), row.end());
  Space file_space(check_id(H5Dget_space(ds), what));
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        what);
  Space mem_space(check_id(H5Screate_simple(rank, count.data(), nullptr), what));
  check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT, data),
        what);
}

inline herr_t set_length(hid_t ds, hsize_t frames, const std::vector<hsize_t>& row) {
  std::vector<hsize_t> dims{frames};
  dims.insert(dims.end(), row.begin(), row.end());
  return H5Dset_extent(ds, dims.data());
}

}  // namespace kelp::io::h5
