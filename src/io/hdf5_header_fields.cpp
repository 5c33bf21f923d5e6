#include "hdf5_header_fields.hpp"

#include "bispec/core/error.hpp"
#include "bispec/io/hdf5_handle.hpp"

namespace bispec::detail {

double read_redshift(hid_t header, const std::string& owner, const std::string& file) {
  if (h5::has_attribute(header, "Redshift"))
    return h5::read_attribute_double(header, "Redshift", owner, file);
  if (h5::has_attribute(header, "Time")) {
    const double a = h5::read_attribute_double(header, "Time", owner, file);
    if (a > 0 && a <= 1) return 1.0 / a - 1.0;
  }
  return 0.0;
}

double find_unit_length(hid_t file, const std::string& path) {
  for (const char* group : {"Parameters", "Header", "Units"}) {
    if (!h5::is_group(file, group)) continue;
    const h5::Id g = h5::open_group(file, group, path);
    if (h5::has_attribute(g.get(), "UnitLength_in_cm"))
      return h5::read_attribute_double(g.get(), "UnitLength_in_cm", group, path);
  }
  return 0;
}

long read_num_files(hid_t file, const std::string& path) {
  if (!h5::is_group(file, "Header")) return 1;
  const h5::Id header = h5::open_group(file, "Header", path);
  for (const char* name : {"NumFilesPerSnapshot", "NumFiles"}) {
    if (!h5::has_attribute(header.get(), name)) continue;
    const long long count = h5::read_attribute_integer(header.get(), name, "Header", path);
    if (count < 1)
      throw Error(path, "Header/" + std::string(name) + " = " + std::to_string(count) + " (must be >= 1)");
    return static_cast<long>(count);
  }
  return 1;
}

}  // namespace bispec::detail
