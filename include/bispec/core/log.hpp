#pragma once
// Rank-0 logging: a start banner and one line per pipeline stage with its wall time.
#include <mpi.h>

#include <string>

namespace bispec {

class Log {
 public:
  Log(MPI_Comm comm, bool quiet);
  // Prints `message` on rank 0 (unless quiet).
  void info(const std::string& message) const;
  // Prints "bispec: warning: MESSAGE" on rank 0's stderr, quiet or not: a warning is not log output.
  void warning(const std::string& message) const;
  bool is_root() const { return rank_ == 0; }

 private:
  int rank_ = 0;
  bool quiet_ = false;
};

// Times one stage: construct at its start, call done() (collective: waits for every rank so that
// the time is the slowest rank's) at its end. Prints "[stage] name ... 1.234 s" on rank 0.
class StageTimer {
 public:
  StageTimer(const Log& log, MPI_Comm comm, std::string name);
  double done(const std::string& detail = "");

 private:
  const Log& log_;
  MPI_Comm comm_;
  std::string name_;
  double start_;
};

// Peak resident memory of this process in bytes (from getrusage).
double peak_memory_bytes();

}  // namespace bispec
