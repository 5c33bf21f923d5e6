// The `bispec` program: MPI and FFTW set-up around bispec_core's subcommands. Every failure ends
// as one line "bispec: where: what" on stderr and exit status 1 on every rank.
#include <mpi.h>

#include <exception>
#include <string>
#include <vector>

#include "bispec/cli/commands.hpp"
#include "bispec/core/error.hpp"
#include "bispec/core/memory_reuse.hpp"
#include "bispec/fft/slab_fft.hpp"

int main(int argc, char** argv) {
  bispec::keep_freed_memory_for_reuse();  // before the first large allocation
  // FUNNELED: worker threads (--threads) compute, only the main thread calls MPI.
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int status = 1;
  {
    const bispec::FftwMpiSession fftw_session;
    const bispec::FailureHandshake failure(MPI_COMM_WORLD);
    try {
      status = bispec::run_command_line(std::vector<std::string>(argv + 1, argv + argc), MPI_COMM_WORLD);
    } catch (const bispec::Error& e) {
      status = failure.exit_status(e.message());
    } catch (const std::exception& e) {
      status = failure.exit_status(std::string("internal error: ") + e.what());
    } catch (...) {
      status = failure.exit_status("internal error: unknown exception");
    }
  }
  MPI_Finalize();
  return status;
}
