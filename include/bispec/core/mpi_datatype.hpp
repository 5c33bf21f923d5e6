#pragma once
// Small MPI helpers shared by the all-to-all exchanges: an owned contiguous datatype (records of
// several doubles travel as one element, which keeps counts within int) and displacements.
#include <mpi.h>

#include <vector>

namespace bispec {

// A committed MPI_Type_contiguous, freed with its owner.
class ContiguousType {
 public:
  ContiguousType(int count, MPI_Datatype element) {
    MPI_Type_contiguous(count, element, &type_);
    MPI_Type_commit(&type_);
  }
  ~ContiguousType() { MPI_Type_free(&type_); }
  ContiguousType(const ContiguousType&) = delete;
  ContiguousType& operator=(const ContiguousType&) = delete;
  MPI_Datatype get() const { return type_; }

 private:
  MPI_Datatype type_ = MPI_DATATYPE_NULL;
};

// Exclusive prefix sum of per-rank counts: where each rank's block starts in an Alltoallv buffer.
inline std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> displs(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r) displs[r] = displs[r - 1] + counts[r - 1];
  return displs;
}

}  // namespace bispec
