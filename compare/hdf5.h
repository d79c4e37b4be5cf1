#pragma once
// Small RAII wrappers over the HDF5 C library: a file, a group, and the few writes qflow
// needs (double and integer datasets of rank 1 or 2, string and number attributes). Every
// HDF5 error becomes a std::runtime_error naming the object.
#include <cstdint>
#include <string>
#include <vector>

#include <hdf5.h>

namespace qflow::compare::hdf5 {

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close, const std::string& what);
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();
  hid_t id() const { return id_; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

class Group {
 public:
  explicit Group(Handle handle) : handle_(std::move(handle)) {}
  Group group(const std::string& name) const;  // creates the subgroup
  void write(const std::string& name, const std::vector<double>& values) const;
  void write(const std::string& name, const std::vector<double>& values, std::size_t rows,
             std::size_t columns) const;
  void write(const std::string& name, const std::vector<std::int64_t>& values) const;
  void attribute(const std::string& name, const std::string& value) const;
  void attribute(const std::string& name, double value) const;
  void attribute(const std::string& name, std::int64_t value) const;

  // Reading back (checkpoints): a subgroup, a dataset of any rank as a flat array, and the
  // attributes written above. Each throws std::runtime_error naming what is missing.
  Group open(const std::string& name) const;
  std::vector<double> read_doubles(const std::string& name) const;
  std::string read_string_attribute(const std::string& name) const;
  double read_double_attribute(const std::string& name) const;
  std::int64_t read_int64_attribute(const std::string& name) const;
  hid_t id() const { return handle_.id(); }

 private:
  Handle handle_;
};

// A new file (truncating any old one at that path), an existing one opened read-only, or a
// scratch file: in memory only (HDF5's core driver without a backing store), discarded when
// closed, the path only its name.
class File {
 public:
  enum class Mode { create, read, scratch };
  explicit File(const std::string& path, Mode mode = Mode::create);
  Group root() const;
  void flush() const;

 private:
  Handle handle_;
  std::string path_;
};

}  // namespace qflow::compare::hdf5
