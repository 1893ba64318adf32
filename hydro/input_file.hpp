// Reading an input file (a case file, a measured velocity record) safely: only a regular file
// (never a FIFO, a device such as /dev/zero or a directory, which could block or never end) of
// at most a given size, checked before it is opened and again while it is read.
#pragma once

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace kelp::hydro {

// Reads the regular file at `path` (at most `max_bytes`) into `text`. Returns "" on success,
// else what is wrong, about the `what` ("case file"): "cannot read case file: it is a FIFO
// (named pipe), not a regular file", "cannot read case file: it is 20000000 bytes, more than
// the limit of 16777216 bytes (16 MiB)", "cannot open case file: No such file or directory".
inline std::string read_regular_file(const std::string& path, std::size_t max_bytes,
                                     const std::string& what, std::string& text) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || st.type() == fs::file_type::not_found)
    return "cannot open " + what + ": " + (ec ? ec.message() : std::string(std::strerror(ENOENT)));
  const std::string cannot = "cannot read " + what + ": it ";
  const auto limit_text = [&] {
    return "the limit of " + std::to_string(max_bytes) + " bytes (" +
           std::to_string(max_bytes / (1024 * 1024)) + " MiB)";
  };
  switch (st.type()) {
    case fs::file_type::regular:
      break;
    case fs::file_type::directory:
      return cannot + "is a directory, not a regular file";
    case fs::file_type::fifo:
      return cannot + "is a FIFO (named pipe), not a regular file";
    case fs::file_type::character:
    case fs::file_type::block:
      return cannot + "is a device, not a regular file";
    case fs::file_type::socket:
      return cannot + "is a socket, not a regular file";
    default:
      return cannot + "is not a regular file";
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    return cannot + "is " + std::to_string(size) + " bytes, more than " + limit_text();
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return "cannot open " + what + ": " + std::strerror(errno);
  text.clear();
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > max_bytes)
      return cannot + "grew past " + limit_text() + " while being read";
    text.append(buf, got);
  }
  if (in.bad())
    return "cannot read " + what + ": " + std::strerror(errno);
  return "";
}

}  // namespace kelp::hydro
