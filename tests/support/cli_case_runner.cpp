// bispec_cli_case_runner: runs many `bispec ARGS...` invocations in one MPI job, each exactly as
// src/main.cpp runs one (run_command_line, then FailureHandshake for a failure), so that the
// end-to-end refusal checks pay for one MPI start-up per script rather than one per case.
//
// Usage: [mpiexec -np R] bispec_cli_case_runner REQUESTS REPLIES
//   REQUESTS, REPLIES: named pipes that rank 0 opens. Each request is one line of fields separated by
//   the unit separator 0x1f: the working directory, the stdout file, the stderr file, then the
//   arguments of `bispec`. Every rank runs the case in that directory with its stdout and stderr
//   sent to the two files (rank 0's output first, then the other ranks' in rank order, as mpiexec
//   would merge them), and rank 0 writes one line "status N" to REPLIES. An empty request line or
//   the end of REQUESTS ends the job.
// A case that does not end within 20 s ends the whole job (SIGALRM), and so does a failure on some
// ranks only (FailureHandshake's MPI_Abort): the caller sees REPLIES close without a status.
#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bispec/cli/commands.hpp"
#include "bispec/core/collective.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/memory_reuse.hpp"
#include "bispec/fft/slab_fft.hpp"

namespace {

constexpr unsigned kCaseSeconds = 20;

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, '\x1f')) fields.push_back(field);
  if (!line.empty() && line.back() == '\x1f') fields.emplace_back();
  return fields;
}

// Points this process's stdout and stderr at files for the lifetime of the object, then back.
class RedirectedOutput {
 public:
  RedirectedOutput(const std::string& out_path, const std::string& err_path) {
    flush_all();
    saved_out_ = dup(STDOUT_FILENO);
    saved_err_ = dup(STDERR_FILENO);
    redirect(out_path, STDOUT_FILENO);
    redirect(err_path, STDERR_FILENO);
  }
  ~RedirectedOutput() {
    flush_all();
    dup2(saved_out_, STDOUT_FILENO);
    dup2(saved_err_, STDERR_FILENO);
    close(saved_out_);
    close(saved_err_);
  }
  RedirectedOutput(const RedirectedOutput&) = delete;
  RedirectedOutput& operator=(const RedirectedOutput&) = delete;

 private:
  static void flush_all() {
    std::cout.flush();
    std::cerr.flush();
    std::fflush(stdout);
    std::fflush(stderr);
  }
  static void redirect(const std::string& path, int fd) {
    const int file = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (file < 0) {
      std::perror(path.c_str());
      std::_Exit(3);
    }
    dup2(file, fd);
    close(file);
  }
  int saved_out_ = -1, saved_err_ = -1;
};

std::string rank_file(const std::string& path, int rank) { return path + ".rank" + std::to_string(rank); }

// Appends the ranks' files to `path` in rank order and removes them.
void merge_rank_files(const std::string& path, int ranks) {
  std::ofstream merged(path, std::ios::binary | std::ios::trunc);
  for (int r = 0; r < ranks; ++r) {
    const std::string part = rank_file(path, r);
    {
      std::ifstream in(part, std::ios::binary);
      merged << in.rdbuf();
    }
    std::remove(part.c_str());
  }
}

// One case, as src/main.cpp would run it on `comm`.
int run_case(const std::vector<std::string>& args, MPI_Comm comm) {
  const bispec::FailureHandshake failure(comm);
  try {
    return bispec::run_command_line(args, comm);
  } catch (const bispec::Error& e) {
    return failure.exit_status(e.message());
  } catch (const std::exception& e) {
    return failure.exit_status(std::string("internal error: ") + e.what());
  } catch (...) {
    return failure.exit_status("internal error: unknown exception");
  }
}

}  // namespace

int main(int argc, char** argv) {
  bispec::keep_freed_memory_for_reuse();
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (argc != 3) {
    if (rank == 0) std::fprintf(stderr, "usage: %s REQUESTS REPLIES\n", argv[0]);
    MPI_Finalize();
    return 2;
  }
  {
    const bispec::FftwMpiSession fftw_session;
    std::ifstream requests;
    std::ofstream replies;
    if (rank == 0) {
      requests.open(argv[1]);
      replies.open(argv[2]);
    }
    const std::string start_dir = [] {
      std::vector<char> buffer(4096);
      return std::string(getcwd(buffer.data(), buffer.size()) ? buffer.data() : ".");
    }();
    for (;;) {
      std::string line;
      if (rank == 0 && !std::getline(requests, line)) line.clear();
      bispec::broadcast_from_root(line, MPI_COMM_WORLD);
      if (line.empty()) break;
      const std::vector<std::string> fields = split_fields(line);
      if (fields.size() < 3) {
        if (rank == 0) std::fprintf(stderr, "cli_case_runner: malformed request\n");
        break;
      }
      const std::vector<std::string> args(fields.begin() + 3, fields.end());
      int status = 1;
      if (chdir(fields[0].c_str()) != 0) {
        std::perror(fields[0].c_str());
        std::_Exit(3);
      }
      {
        const RedirectedOutput output(rank_file(fields[1], rank), rank_file(fields[2], rank));
        alarm(kCaseSeconds);
        status = run_case(args, MPI_COMM_WORLD);
        alarm(0);
      }
      MPI_Allreduce(MPI_IN_PLACE, &status, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      if (chdir(start_dir.c_str()) != 0) std::_Exit(3);
      if (rank == 0) {
        merge_rank_files(fields[1], ranks);
        merge_rank_files(fields[2], ranks);
        replies << "status " << status << std::endl;
      }
    }
  }
  MPI_Finalize();
  return 0;
}
