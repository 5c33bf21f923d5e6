#pragma once
// Header fields that Gadget-style HDF5 files (snapshots, group catalogues, generic catalogues) share,
// each read the same way by every reader, with the fallbacks docs/inputs.md lists for fields a
// hand-made file may lack.
#include <hdf5.h>

#include <string>

namespace bispec::detail {

// Header/Redshift if present; else 1/Time − 1 from Header/Time (the scale factor) when it is in
// (0, 1]; else 0. `header` is the group (or file) holding the attributes, `owner` its name in messages.
double read_redshift(hid_t header, const std::string& owner, const std::string& file);

// UnitLength_in_cm from the first of the groups Parameters, Header, Units that has it; 0 if none does.
double find_unit_length(hid_t file, const std::string& path);

// The number of pieces a file says its set has: Header/NumFilesPerSnapshot (snapshots) or
// Header/NumFiles (group catalogues), 1 if neither is there. Throws Error(path, ...) if < 1.
long read_num_files(hid_t file, const std::string& path);

}  // namespace bispec::detail
