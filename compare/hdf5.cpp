#include "compare/hdf5.h"

#include <stdexcept>

namespace qflow::compare::hdf5 {

namespace {

hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: cannot " + what);
  return id;
}

void checked_status(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: cannot " + what);
}

void write_dataset(hid_t parent, const std::string& name, hid_t type, const void* data,
                   const std::vector<hsize_t>& dims) {
  Handle space(checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                       "create dataspace for " + name), H5Sclose, name);
  Handle set(checked(H5Dcreate2(parent, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT,
                                H5P_DEFAULT), "create dataset " + name), H5Dclose, name);
  checked_status(H5Dwrite(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + name);
}

void write_attribute(hid_t parent, const std::string& name, hid_t type, const void* data) {
  Handle space(checked(H5Screate(H5S_SCALAR), "create attribute space"), H5Sclose, name);
  Handle attribute(checked(H5Acreate2(parent, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                           "create attribute " + name), H5Aclose, name);
  checked_status(H5Awrite(attribute.id(), type, data), "write attribute " + name);
}

}  // namespace

Handle::Handle(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
  if (id_ < 0) throw std::runtime_error("HDF5: invalid handle for " + what);
}
Handle::Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) {
  other.id_ = H5I_INVALID_HID;
}
Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = other.id_;
    close_ = other.close_;
    other.id_ = H5I_INVALID_HID;
  }
  return *this;
}
Handle::~Handle() {
  if (id_ >= 0 && close_ != nullptr) close_(id_);
}

Group Group::group(const std::string& name) const {
  return Group(Handle(checked(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                              "create group " + name), H5Gclose, name));
}

void Group::write(const std::string& name, const std::vector<double>& values) const {
  write_dataset(id(), name, H5T_NATIVE_DOUBLE, values.data(), {values.size()});
}

void Group::write(const std::string& name, const std::vector<double>& values, std::size_t rows,
                  std::size_t columns) const {
  if (values.size() != rows * columns) throw std::invalid_argument("HDF5: " + name + " has the wrong size");
  write_dataset(id(), name, H5T_NATIVE_DOUBLE, values.data(), {rows, columns});
}

void Group::write(const std::string& name, const std::vector<std::int64_t>& values) const {
  write_dataset(id(), name, H5T_NATIVE_INT64, values.data(), {values.size()});
}

void Group::attribute(const std::string& name, const std::string& value) const {
  Handle type(checked(H5Tcopy(H5T_C_S1), "copy string type"), H5Tclose, name);
  checked_status(H5Tset_size(type.id(), value.empty() ? 1 : value.size()), "size string type");
  checked_status(H5Tset_cset(type.id(), H5T_CSET_UTF8), "set UTF-8");
  write_attribute(id(), name, type.id(), value.empty() ? "" : value.data());
}

void Group::attribute(const std::string& name, double value) const {
  write_attribute(id(), name, H5T_NATIVE_DOUBLE, &value);
}

void Group::attribute(const std::string& name, std::int64_t value) const {
  write_attribute(id(), name, H5T_NATIVE_INT64, &value);
}

namespace {

hid_t open_file(const std::string& path, File::Mode mode) {
  switch (mode) {
    case File::Mode::create:
      return checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create file " + path);
    case File::Mode::read:
      return checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open file " + path);
    case File::Mode::scratch: {
      const Handle access(checked(H5Pcreate(H5P_FILE_ACCESS), "create a file access list"), H5Pclose, path);
      checked_status(H5Pset_fapl_core(access.id(), 1 << 20, 0), "keep " + path + " in memory");
      return checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id()), "create scratch file " + path);
    }
  }
  throw std::invalid_argument("HDF5: unknown file mode");
}

}  // namespace

File::File(const std::string& path, Mode mode) : handle_(open_file(path, mode), H5Fclose, path), path_(path) {}

Group Group::open(const std::string& name) const {
  return Group(Handle(checked(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), "open group " + name),
                      H5Gclose, name));
}

std::vector<double> Group::read_doubles(const std::string& name) const {
  Handle set(checked(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose, name);
  Handle space(checked(H5Dget_space(set.id()), "read the shape of " + name), H5Sclose, name);
  const hssize_t count = H5Sget_simple_extent_npoints(space.id());
  if (count < 0) throw std::runtime_error("HDF5: cannot size dataset " + name);
  std::vector<double> values(static_cast<std::size_t>(count));
  if (count > 0) {
    checked_status(H5Dread(set.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                   "read dataset " + name);
  }
  return values;
}

namespace {

template <class T>
T read_scalar_attribute(hid_t parent, const std::string& name, hid_t type) {
  Handle attribute(checked(H5Aopen(parent, name.c_str(), H5P_DEFAULT), "open attribute " + name),
                   H5Aclose, name);
  T value{};
  checked_status(H5Aread(attribute.id(), type, &value), "read attribute " + name);
  return value;
}

}  // namespace

double Group::read_double_attribute(const std::string& name) const {
  return read_scalar_attribute<double>(id(), name, H5T_NATIVE_DOUBLE);
}

std::int64_t Group::read_int64_attribute(const std::string& name) const {
  return read_scalar_attribute<std::int64_t>(id(), name, H5T_NATIVE_INT64);
}

std::string Group::read_string_attribute(const std::string& name) const {
  Handle attribute(checked(H5Aopen(id(), name.c_str(), H5P_DEFAULT), "open attribute " + name),
                   H5Aclose, name);
  Handle type(checked(H5Aget_type(attribute.id()), "type of attribute " + name), H5Tclose, name);
  const std::size_t size = H5Tget_size(type.id());
  std::string value(size, '\0');
  checked_status(H5Aread(attribute.id(), type.id(), value.data()), "read attribute " + name);
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

Group File::root() const {
  return Group(Handle(checked(H5Gopen2(handle_.id(), "/", H5P_DEFAULT), "open root of " + path_),
                      H5Gclose, path_));
}

void File::flush() const { checked_status(H5Fflush(handle_.id(), H5F_SCOPE_GLOBAL), "flush " + path_); }

}  // namespace qflow::compare::hdf5
