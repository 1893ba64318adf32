// Text helpers for the XDMF files kelp writes next to its HDF5 output: XML escaping and the
// atomic replacement of an index (written to PATH.tmp, then renamed).
#pragma once

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "io/run_output.hpp"  // OutputError

namespace kelp::io {

// Escapes the five XML special characters for use in an attribute value.
inline std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Replaces `path` by `text` atomically: written to `tmp` first, then renamed over `path`.
// Throws OutputError naming the file and the reason.
inline void write_file_atomically(const std::string& path, const std::string& tmp,
                                  const std::string& text) {
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw OutputError("cannot open '" + tmp + "': " + std::strerror(errno));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out)
      throw OutputError("cannot write '" + tmp + "': " + std::strerror(errno));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw OutputError("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
}

}  // namespace kelp::io
