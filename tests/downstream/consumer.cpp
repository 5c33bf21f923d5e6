// Measures P(k) and B of a plane wave on a 16^3 mesh through an installed bispec (find_package).
#include <mpi.h>

#include <bispec/fft/slab_fft.hpp>
#include <bispec/pipeline/measure.hpp>
#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int status = 1;
  {
    const bispec::FftwMpiSession fftw;
    const int n = 16;
    std::vector<double> delta(n * n * n);
    for (int i = 0; i < n * n * n; ++i) delta[i] = 0.1 * std::cos(2 * M_PI * 2 * (i / (n * n)) / n);
    bispec::MeshArray mesh;
    mesh.values = delta.data();
    mesh.ngrid = n;
    mesh.box = 100;
    bispec::MeasureParams params;
    params.quiet = true;
    params.cache_dir = "none";
    const bispec::Measurement m = bispec::measure_mesh(mesh, params, MPI_COMM_WORLD);
    std::printf("%zu P bins, %zu triangles, P[0] = %.6g\n", m.power().size(), m.bispectrum().size(),
                m.power().P[0]);
    status = m.power().size() > 0 && m.bispectrum().size() > 0 && m.power().P[0] > 0 ? 0 : 1;
  }
  MPI_Finalize();
  return status;
}
