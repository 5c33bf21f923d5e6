#pragma once
// Writes .npy files as NumPy's format description says (version 1.0: magic, version, a 2-byte
// header length, the dict padded with spaces to a multiple of 64 bytes and ending in '\n', then the
// data), for the reader tests; independent of the reader's own parser.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace bispec::testing {

// `values` are row-major (C order) rows of `columns`; stored as float32 when `single`, in Fortran
// order (column after column) when `fortran`. `descr` overrides the dtype string (e.g. ">f8", "<i8")
// for files that must be refused; the data are then written as float64 bytes regardless.
inline void write_npy(const std::string& path, const std::vector<double>& values, std::size_t columns,
                      bool single = false, bool fortran = false, const std::string& descr = "",
                      const std::string& shape_override = "") {
  const std::size_t rows = values.size() / columns;
  const std::string type = descr.empty() ? (single ? "<f4" : "<f8") : descr;
  const std::string shape = shape_override.empty()
                                ? "(" + std::to_string(rows) + ", " + std::to_string(columns) + ")"
                                : shape_override;
  std::string dict = "{'descr': '" + type + "', 'fortran_order': " + (fortran ? "True" : "False") +
                     ", 'shape': " + shape + ", }";
  while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const auto length = static_cast<std::uint16_t>(dict.size());
  const unsigned char length_bytes[2] = {static_cast<unsigned char>(length & 0xff),
                                         static_cast<unsigned char>(length >> 8)};
  out.write(reinterpret_cast<const char*>(length_bytes), 2);
  out.write(dict.data(), static_cast<std::streamsize>(dict.size()));
  const bool as_single = descr.empty() && single;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const std::size_t index = fortran ? (k % rows) * columns + k / rows : k;  // k-th stored element
    if (as_single) {
      const auto v = static_cast<float>(values[index]);
      out.write(reinterpret_cast<const char*>(&v), sizeof v);
    } else {
      out.write(reinterpret_cast<const char*>(&values[index]), sizeof(double));
    }
  }
}

}  // namespace bispec::testing
