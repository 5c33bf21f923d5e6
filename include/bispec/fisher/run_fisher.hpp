#pragma once
// `bispec fisher` (docs/fisher.md): σ(fNL) forecasts from the paired members of a realization suite,
// one per redshift, written as OUT.txt (the kmax scan) and OUT.h5 (derivatives, covariances, scan).
#include <mpi.h>

#include <string>
#include <vector>

#include "bispec/fisher/forecast.hpp"

namespace bispec {

struct FisherParams {
  // `bispec measure` result files, or folders: a suite's results tree (DIR/members/*/z*.h5) or a
  // folder of member files (DIR/*.h5).
  std::vector<std::string> inputs;
  std::string output;  // OUT (a trailing .h5, .hdf5 or .txt is dropped): OUT.txt and OUT.h5
  CovarianceKind covariance = CovarianceKind::gaussian;
  double kmax = 0;  // h/Mpc; 0: every point
  bool overwrite = false;
  bool quiet = false;
  std::string config_file;

  // Options alone (no file system): required ones and ranges. Throws Error naming the option.
  void validate() const;
};

// OUT.txt and OUT.h5 for one redshift (`several`: OUT.zZ.txt, OUT.zZ.h5, Z as in the suite's names).
std::string fisher_table_path(const std::string& output, double redshift, bool several);
std::string fisher_hdf5_path(const std::string& output, double redshift, bool several);

// The member files named by `inputs`, folders expanded (sorted); Error naming an input that is
// neither a file nor a folder holding members.
std::vector<std::string> expand_member_inputs(const std::vector<std::string>& inputs);

struct FisherResult {
  FisherSuite suite;
  Forecast forecast;
  std::string table_path, hdf5_path;
};

// Collective. Rank 0 reads, forecasts and writes (every output under a temporary name, renamed once
// all are written); the others wait; an error is raised on every rank. Returns the forecasts by
// redshift on rank 0 (empty elsewhere).
std::vector<FisherResult> run_fisher(const FisherParams& params, MPI_Comm comm);

// Root only: the two files of one forecast, into already-named temporary files.
void write_fisher_table(const FisherResult& result, const std::string& file_path,
                        const std::string& report_path);
void write_fisher_hdf5(const FisherResult& result, const std::string& file_path,
                       const std::string& report_path);

}  // namespace bispec
