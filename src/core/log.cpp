#include "bispec/core/log.hpp"

#include <sys/resource.h>

#include <cstdio>

namespace bispec {

Log::Log(MPI_Comm comm, bool quiet) : quiet_(quiet) { MPI_Comm_rank(comm, &rank_); }

void Log::info(const std::string& message) const {
  if (rank_ == 0 && !quiet_) {
    std::printf("%s\n", message.c_str());
    std::fflush(stdout);
  }
}

void Log::warning(const std::string& message) const {
  if (rank_ != 0) return;
  std::fflush(stdout);
  std::fprintf(stderr, "bispec: warning: %s\n", message.c_str());
  std::fflush(stderr);
}

StageTimer::StageTimer(const Log& log, MPI_Comm comm, std::string name)
    : log_(log), comm_(comm), name_(std::move(name)), start_(MPI_Wtime()) {}

double StageTimer::done(const std::string& detail) {
  MPI_Barrier(comm_);
  const double elapsed = MPI_Wtime() - start_;
  char line[512];
  std::snprintf(line, sizeof line, "[stage] %-22s %9.3f s%s%s", name_.c_str(), elapsed,
                detail.empty() ? "" : "  ", detail.c_str());
  log_.info(line);
  return elapsed;
}

double peak_memory_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0;  // Linux reports kilobytes
}

}  // namespace bispec
