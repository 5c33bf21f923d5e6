#pragma once
// Subcommand dispatch for the `bispec` program, its help texts, and the way a failed run ends.
#include <mpi.h>

#include <string>
#include <vector>

namespace bispec {

// Runs `bispec ARGS...` (argv without the program name) on `comm`: a subcommand, `help [SUBCOMMAND]`,
// `--help` or `--version`. Help and version go to stdout on rank 0. Returns the exit status.
// Collective; throws bispec::Error on every rank together for bad usage or bad input (an unknown
// subcommand's message lists the known ones).
int run_command_line(const std::vector<std::string>& args, MPI_Comm comm);

std::string program_usage();  // `bispec --help`
std::string measure_usage();  // `bispec measure --help`

// How a failed run ends without hanging. Errors are normally raised on every rank together; a rank
// that catches one calls exit_status(), which waits (without blocking forever) until every rank has
// done the same. Then rank 0 alone prints "bispec: <message>" to stderr and 1 is returned, for main
// to return after MPI_Finalize. If some rank has not failed within `grace_seconds` (it may be
// waiting in a collective that will never complete), this rank prints its own message and calls
// MPI_Abort on the communicator, so that the job cannot hang.
class FailureHandshake {
 public:
  // Collective. The handshake runs on a duplicate of `comm`, so that it cannot be matched against a
  // collective another rank is still inside.
  explicit FailureHandshake(MPI_Comm comm);
  ~FailureHandshake();
  FailureHandshake(const FailureHandshake&) = delete;
  FailureHandshake& operator=(const FailureHandshake&) = delete;

  int exit_status(const std::string& message, double grace_seconds = 10.0) const;

 private:
  MPI_Comm comm_;
  MPI_Comm handshake_comm_ = MPI_COMM_NULL;
};

}  // namespace bispec
