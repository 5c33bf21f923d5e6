#include "bispec/io/gadget_hdf5_writer.hpp"

#include <cmath>
#include <cstdint>
#include <numeric>

#include "bispec/core/error.hpp"
#include "bispec/io/atomic_output.hpp"
#include "bispec/io/hdf5_handle.hpp"

namespace bispec {

namespace {

constexpr int n_gadget_types = 6;
constexpr double kpc_in_cm = 3.085678e21;
constexpr double mpc_in_cm = 3.085678e24;

void check_spec(const std::string& stem, const GadgetHdf5WriteSpec& spec, const std::vector<double>& pos) {
  if (!(spec.box > 0) || !std::isfinite(spec.box))
    throw Error(stem, "snapshot box must be a positive length");
  if (spec.nfiles < 1) throw Error(stem, "a snapshot needs at least one file");
  if (spec.ptype < 0 || spec.ptype >= n_gadget_types) throw Error(stem, "particle type must be 0..5");
  if (!(spec.particle_mass > 0) || !std::isfinite(spec.particle_mass))
    throw Error(stem, "particle mass must be positive");
  if (pos.size() % 3 != 0) throw Error(stem, "positions are not x y z triplets");
}

std::uint64_t piece_begin(std::uint64_t n, int piece, int pieces) {
  const auto i = static_cast<std::uint64_t>(piece), k = static_cast<std::uint64_t>(pieces);
  return n / k * i + std::min(i, n % k);
}

void write_piece(const TemporaryOutput& output, const GadgetHdf5WriteSpec& spec,
                 const std::vector<double>& pos, std::uint64_t first, std::uint64_t count) {
  const double length_unit = spec.kpc ? 1e3 : 1.0;  // file length per Mpc/h
  const auto n_total = static_cast<std::uint64_t>(pos.size() / 3);
  const auto type = static_cast<std::size_t>(spec.ptype);

  const std::string& path = output.final_path();  // errors name the file the user will look for
  h5::Id file = h5::create_file(output.path());
  {
    const h5::Id header = h5::create_group(file.get(), "Header", path);
    std::vector<std::uint64_t> this_file(n_gadget_types, 0), total(n_gadget_types, 0);
    this_file[type] = count;
    total[type] = n_total;
    std::vector<double> mass_table(n_gadget_types, 0.0);
    mass_table[type] = spec.particle_mass;
    const hid_t h = header.get();
    h5::write_attribute(h, "BoxSize", spec.box * length_unit, path);
    h5::write_attribute(h, "Redshift", spec.redshift, path);
    h5::write_attribute(h, "Time", 1.0 / (1.0 + spec.redshift), path);
    h5::write_attribute(h, "NumPart_ThisFile", this_file, path);
    h5::write_attribute(h, "NumPart_Total", total, path);
    h5::write_attribute(h, "NumPart_Total_HighWord", std::vector<std::uint32_t>(n_gadget_types, 0), path);
    h5::write_attribute(h, "MassTable", mass_table, path);
    h5::write_attribute(h, "NumFilesPerSnapshot", spec.nfiles, path);
    h5::write_attribute(h, "Flag_DoublePrecision", spec.double_precision ? 1 : 0, path);
    h5::write_attribute(h, "BispecLatticeICs", spec.lattice_ics ? 1 : 0, path);
    if (spec.fnl) h5::write_attribute(h, "fnl", *spec.fnl, path);
    if (spec.seed) h5::write_attribute(h, "seed", *spec.seed, path);

    const h5::Id parameters = h5::create_group(file.get(), "Parameters", path);
    h5::write_attribute(parameters.get(), "UnitLength_in_cm", spec.kpc ? kpc_in_cm : mpc_in_cm, path);

    const std::string group = "PartType" + std::to_string(spec.ptype);
    std::vector<double> coordinates(pos.begin() + static_cast<std::ptrdiff_t>(3 * first),
                                    pos.begin() + static_cast<std::ptrdiff_t>(3 * (first + count)));
    if (spec.kpc)
      for (double& x : coordinates) x *= length_unit;
    h5::write_dataset(file.get(), group + "/Coordinates", coordinates.data(), {count, 3},
                      spec.double_precision ? H5T_IEEE_F64LE : H5T_IEEE_F32LE, path);
    std::vector<std::uint64_t> ids(static_cast<std::size_t>(count));
    std::iota(ids.begin(), ids.end(), first + 1);
    h5::write_dataset(file.get(), group + "/ParticleIDs", ids.data(), {count}, H5T_STD_U64LE, path);
  }
  h5::close_file(file, path);
}

}  // namespace

std::vector<std::string> write_gadget_hdf5(const std::string& stem, const GadgetHdf5WriteSpec& spec,
                                           const std::vector<double>& pos) {
  check_spec(stem, spec, pos);
  const auto n = static_cast<std::uint64_t>(pos.size() / 3);
  std::vector<TemporaryOutput> outputs;
  std::vector<std::string> names;
  for (int i = 0; i < spec.nfiles; ++i) {
    names.push_back(spec.nfiles == 1 ? stem + ".hdf5" : stem + "." + std::to_string(i) + ".hdf5");
    outputs.emplace_back(names.back());
    const std::uint64_t first = piece_begin(n, i, spec.nfiles), last = piece_begin(n, i + 1, spec.nfiles);
    write_piece(outputs.back(), spec, pos, first, last - first);
  }
  for (auto& output : outputs) output.commit();
  return names;
}

}  // namespace bispec
