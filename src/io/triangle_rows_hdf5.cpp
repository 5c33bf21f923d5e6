#include "bispec/io/triangle_rows_hdf5.hpp"

#include <cstdint>

namespace bispec {

void write_triangle_rows(hid_t group, const TriangleRows& t, const std::string& file) {
  write_column(group, "i1", t.i1, H5T_STD_I32LE, file);
  write_column(group, "i2", t.i2, H5T_STD_I32LE, file);
  write_column(group, "i3", t.i3, H5T_STD_I32LE, file);
  write_column(group, "k1", t.k1, H5T_IEEE_F64LE, file);
  write_column(group, "k2", t.k2, H5T_IEEE_F64LE, file);
  write_column(group, "k3", t.k3, H5T_IEEE_F64LE, file);
  write_column(group, "k1_eff", t.k1_eff, H5T_IEEE_F64LE, file);
  write_column(group, "k2_eff", t.k2_eff, H5T_IEEE_F64LE, file);
  write_column(group, "k3_eff", t.k3_eff, H5T_IEEE_F64LE, file);
  write_column(group, "cos12_eff", t.cos12_eff, H5T_IEEE_F64LE, file);
  write_column(group, "ntri", t.ntri, H5T_STD_I64LE, file);
}

TriangleRows read_triangle_rows(hid_t group, const std::string& file) {
  TriangleRows t;
  t.i1 = h5::read_dataset_1d<int>(group, "i1", file);
  t.i2 = h5::read_dataset_1d<int>(group, "i2", file);
  t.i3 = h5::read_dataset_1d<int>(group, "i3", file);
  t.k1 = h5::read_dataset_1d<double>(group, "k1", file);
  t.k2 = h5::read_dataset_1d<double>(group, "k2", file);
  t.k3 = h5::read_dataset_1d<double>(group, "k3", file);
  t.k1_eff = h5::read_dataset_1d<double>(group, "k1_eff", file);
  t.k2_eff = h5::read_dataset_1d<double>(group, "k2_eff", file);
  t.k3_eff = h5::read_dataset_1d<double>(group, "k3_eff", file);
  t.cos12_eff = h5::read_dataset_1d<double>(group, "cos12_eff", file);
  t.ntri = h5::read_dataset_1d<std::int64_t>(group, "ntri", file);
  return t;
}

}  // namespace bispec
