#include "bispec/core/collective.hpp"

#include <string>
#include <vector>

namespace bispec {

bool any_rank_failed(MPI_Comm comm, bool local_ok) {
  int ok = local_ok ? 1 : 0, all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_LAND, comm);
  return all_ok == 0;
}

void broadcast_from_root(bool& value, MPI_Comm comm) {
  int flag = value ? 1 : 0;
  MPI_Bcast(&flag, 1, MPI_INT, 0, comm);
  value = flag != 0;
}

void broadcast_from_root(int& value, MPI_Comm comm) { MPI_Bcast(&value, 1, MPI_INT, 0, comm); }

void broadcast_from_root(std::string& value, MPI_Comm comm) {
  unsigned long long length = value.size();
  MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  value.resize(static_cast<std::size_t>(length));
  MPI_Bcast(value.data(), static_cast<int>(length), MPI_CHAR, 0, comm);
}

namespace {
template <class T>
void broadcast_vector(std::vector<T>& values, MPI_Datatype type, MPI_Comm comm) {
  unsigned long long length = values.size();
  MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  values.resize(static_cast<std::size_t>(length));
  MPI_Bcast(values.data(), static_cast<int>(length), type, 0, comm);
}
}  // namespace

void broadcast_from_root(std::vector<int>& values, MPI_Comm comm) { broadcast_vector(values, MPI_INT, comm); }

void broadcast_from_root(std::vector<double>& values, MPI_Comm comm) { broadcast_vector(values, MPI_DOUBLE, comm); }

void collective_try(MPI_Comm comm, const std::function<void()>& work) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::string where, what;
  bool failed = false;
  try {
    work();
  } catch (const Error& e) {
    failed = true;
    where = e.where();
    what = e.what();
  } catch (const std::exception& e) {
    failed = true;
    what = e.what();
  }
  int candidate = failed ? rank : size, first_failed = size;
  MPI_Allreduce(&candidate, &first_failed, 1, MPI_INT, MPI_MIN, comm);
  if (first_failed == size) return;

  // Broadcast "where\0what" from the first failing rank.
  std::string packed = where + '\0' + what;
  int length = static_cast<int>(packed.size());
  MPI_Bcast(&length, 1, MPI_INT, first_failed, comm);
  std::vector<char> buffer(packed.begin(), packed.end());
  buffer.resize(static_cast<std::size_t>(length));
  MPI_Bcast(buffer.data(), length, MPI_CHAR, first_failed, comm);
  std::string received(buffer.begin(), buffer.end());
  const auto split = received.find('\0');
  throw Error(received.substr(0, split), received.substr(split + 1));
}

}  // namespace bispec
