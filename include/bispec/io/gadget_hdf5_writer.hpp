#pragma once
// Gadget-4-layout HDF5 snapshots, for tests, the built-in example and initial conditions. Serial:
// one process writes every piece.
#include <optional>
#include <string>
#include <vector>

namespace bispec {

struct GadgetHdf5WriteSpec {
  double box = 0;  // Mpc/h
  double redshift = 0;
  int nfiles = 1;
  bool kpc = false;  // write lengths in kpc/h, with Parameters/UnitLength_in_cm = 3.085678e21
  bool double_precision = false;
  std::optional<double> fnl;
  std::optional<long long> seed;
  bool lattice_ics = false;  // Header/BispecLatticeICs = 1
  double particle_mass = 1.0;
  int ptype = 1;
};

// `pos`: x y z triplets in Mpc/h. Writes STEM.hdf5 (nfiles == 1) or STEM.0.hdf5 ... STEM.K-1.hdf5,
// each piece holding a contiguous, near-equal part of the particles in order: Header (BoxSize,
// Redshift, Time = 1/(1+z), NumPart_ThisFile, NumPart_Total, NumPart_Total_HighWord = 0, MassTable,
// NumFilesPerSnapshot, Flag_DoublePrecision, BispecLatticeICs and fnl, seed when set),
// Parameters/UnitLength_in_cm, PartType{ptype}/Coordinates and PartType{ptype}/ParticleIDs (uint64,
// 1-based, in order). Existing files are replaced; every piece goes through a temporary name and
// none is renamed into place unless all were written. Returns the file names.
std::vector<std::string> write_gadget_hdf5(const std::string& stem, const GadgetHdf5WriteSpec& spec,
                                           const std::vector<double>& pos);

}  // namespace bispec
