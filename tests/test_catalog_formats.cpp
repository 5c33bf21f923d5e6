// The parts of the catalogue readers that need no MPI: the .npy header parser (against headers
// written by hand as NumPy's format description gives them) and the --columns list.
#include <gtest/gtest.h>

#include <string>

#include "bispec/core/error.hpp"
#include "bispec/core/measure_params.hpp"
#include "bispec/io/npy_reader.hpp"
#include "error_of.hpp"

namespace bispec {
namespace {

using testing::error_of;

// Magic, version, little-endian header length in 2 (version 1) or 4 bytes, then the dict.
std::string npy_header(int major, const std::string& dict) {
  std::string bytes = std::string("\x93NUMPY", 6) + static_cast<char>(major) + '\0';
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  for (std::size_t i = 0; i < length_bytes; ++i) bytes += static_cast<char>((dict.size() >> (8 * i)) & 0xff);
  return bytes + dict;
}

TEST(NpyHeader, VersionsOrdersAndShapes) {
  const std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (1000, 4), }        \n";
  NpyHeader h = parse_npy_header(npy_header(1, dict), "a.npy");
  EXPECT_EQ(h.descr, "<f8");
  EXPECT_EQ(h.item_bytes(), 8);
  EXPECT_FALSE(h.fortran_order);
  EXPECT_EQ(h.shape, (std::vector<std::uint64_t>{1000, 4}));
  EXPECT_EQ(h.data_offset, 10 + dict.size());

  const std::string compact = "{'descr':'<f4','fortran_order':True,'shape':(7,3)}\n";
  h = parse_npy_header(npy_header(2, compact), "b.npy");
  EXPECT_EQ(h.descr, "<f4");
  EXPECT_TRUE(h.fortran_order);
  EXPECT_EQ(h.shape, (std::vector<std::uint64_t>{7, 3}));
  EXPECT_EQ(h.data_offset, 12 + compact.size());

  h = parse_npy_header(npy_header(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (5,), }\n"), "c.npy");
  EXPECT_EQ(h.shape, (std::vector<std::uint64_t>{5}));
}

TEST(NpyHeader, DamagedHeadersAreErrorsNamingTheFile) {
  EXPECT_EQ(error_of([] { parse_npy_header("not numpy", "x.npy"); }).where(), "x.npy");
  const std::string whole = npy_header(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (5, 3), }\n");
  EXPECT_NE(
      std::string(error_of([&] { parse_npy_header(whole.substr(0, 30), "t.npy"); }).what()).find("truncated"),
      std::string::npos);
  const Error structured = error_of([] {
    parse_npy_header(npy_header(1, "{'descr': [('x', '<f8')], 'fortran_order': False, 'shape': (5,), }\n"),
                     "s.npy");
  });
  EXPECT_NE(std::string(structured.what()).find("structured"), std::string::npos) << structured.what();
  const Error no_shape = error_of(
      [] { parse_npy_header(npy_header(1, "{'descr': '<f8', 'fortran_order': False}\n"), "n.npy"); });
  EXPECT_STREQ(no_shape.what(), "the .npy header has no 'shape' entry");
}

TEST(CatalogColumns, ParsePrintAndRefuse) {
  const CatalogColumns c = parse_catalog_columns("position=halos/Pos,weight=Mass,velocity=Vel");
  EXPECT_EQ(c.position, "halos/Pos");
  EXPECT_EQ(c.weight, "Mass");
  EXPECT_EQ(c.velocity, "Vel");
  EXPECT_EQ(to_string(c), "position=halos/Pos,weight=Mass,velocity=Vel");
  EXPECT_EQ(parse_catalog_columns(to_string(c)).weight, "Mass");
  EXPECT_THROW(parse_catalog_columns("weight=Mass"), Error);            // no position
  EXPECT_THROW(parse_catalog_columns("position=A,position=B"), Error);  // twice
  EXPECT_THROW(parse_catalog_columns("position=A,mass=M"), Error);      // unknown key
  EXPECT_THROW(parse_catalog_columns("position"), Error);
}

}  // namespace
}  // namespace bispec
