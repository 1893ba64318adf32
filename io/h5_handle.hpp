// Small RAII wrappers over HDF5 C API identifiers, plus helpers that silence HDF5's automatic
// error printing and turn a failed HDF5 call into an OutputError carrying the library's reason.
// Private to kelp_io (and its tests); not part of the public output API.
#pragma once

#include <hdf5.h>

#include <string>
#include <utility>
#include <vector>

#include "io/run_output.hpp"

namespace kelp::io::h5 {

// Owns one HDF5 identifier and releases it with Close (H5Fclose, H5Dclose, ...).
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Releases the identifier; returns the close status (0 when nothing was held).
  herr_t reset() {
    herr_t status = 0;
    if (id_ >= 0)
      status = Close(id_);
    id_ = H5I_INVALID_HID;
    return status;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using File = Handle<H5Fclose>;
using Group = Handle<H5Gclose>;
using Dataset = Handle<H5Dclose>;
using Space = Handle<H5Sclose>;
using Type = Handle<H5Tclose>;
using Plist = Handle<H5Pclose>;
using Attribute = Handle<H5Aclose>;

// Turns off HDF5's automatic error-stack printing for its lifetime and restores the previous
// handler afterwards.
class ErrorSilencer {
 public:
  ErrorSilencer() {
    if (H5Eget_auto2(H5E_DEFAULT, &func_, &data_) < 0)
      func_ = nullptr;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~ErrorSilencer() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  ErrorSilencer(const ErrorSilencer&) = delete;
  ErrorSilencer& operator=(const ErrorSilencer&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The reason for the last HDF5 failure: the outermost and innermost messages of the current
// error stack (the innermost usually carries errno's text), joined by "; ". Clears the stack.
inline std::string error_reason() {
  std::vector<std::string> descs;
  auto walk = [](unsigned, const H5E_error2_t* err, void* data) -> herr_t {
    if (err == nullptr || err->desc == nullptr)
      return 0;
    std::string desc = err->desc;
    for (char& c : desc)
      if (c == '\n' || c == '\r')
        c = ' ';
    auto* out = static_cast<std::vector<std::string>*>(data);
    if (!desc.empty() && (out->empty() || out->back() != desc))
      out->push_back(desc);
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk, &descs);
  H5Eclear2(H5E_DEFAULT);
  if (descs.empty())
    return "unknown HDF5 error";
  if (descs.size() == 1)
    return descs.front();
  return descs.front() + "; " + descs.back();
}

// Throws OutputError("<what>: <HDF5 reason>") when status is negative.
inline void check(herr_t status, const std::string& what) {
  if (status < 0)
    throw OutputError(what + ": " + error_reason());
}

// Returns id, or throws OutputError("<what>: <HDF5 reason>") when it is invalid.
inline hid_t check_id(hid_t id, const std::string& what) {
  if (id < 0)
    throw OutputError(what + ": " + error_reason());
  return id;
}

// Creates or overwrites a scalar variable-length UTF-8 string attribute of obj.
inline void write_string_attr(hid_t obj, const char* name, const std::string& value,
                              const std::string& where) {
  const std::string what = "writing attribute '" + std::string(name) + "' of " + where;
  Type type(check_id(H5Tcopy(H5T_C_S1), what));
  check(H5Tset_size(type.get(), H5T_VARIABLE), what);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), what);
  const htri_t exists = H5Aexists(obj, name);
  check(exists, what);
  if (exists > 0)
    check(H5Adelete(obj, name), what);
  Space space(check_id(H5Screate(H5S_SCALAR), what));
  Attribute attr(
      check_id(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), what));
  const char* text = value.c_str();
  check(H5Awrite(attr.get(), type.get(), &text), what);
}

// Creates or overwrites a scalar numeric attribute (file_type on disk, mem_type of T).
template <typename T>
void write_scalar_attr(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, T value,
                       const std::string& where) {
  const std::string what = "writing attribute '" + std::string(name) + "' of " + where;
  const htri_t exists = H5Aexists(obj, name);
  check(exists, what);
  if (exists > 0)
    check(H5Adelete(obj, name), what);
  Space space(check_id(H5Screate(H5S_SCALAR), what));
  Attribute attr(
      check_id(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), what));
  check(H5Awrite(attr.get(), mem_type, &value), what);
}

}  // namespace kelp::io::h5
