#include "study_ranks.hpp"

#include <cstdlib>

#ifdef SIPDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace sipdem::cli {

namespace {
// Started by mpirun (OpenMPI, or a PMI/PMIx launcher)? A plain start skips MPI_Init, which
// as a singleton would start an MPI runtime for nothing.
bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_RANK");
}
}  // namespace

#ifdef SIPDEM_HAVE_MPI

StudyRanks::StudyRanks() {
  if (!launched_by_mpirun()) return;
  MPI_Init(nullptr, nullptr);
  mpi_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

StudyRanks::~StudyRanks() {
  if (mpi_) MPI_Finalize();
}

void StudyRanks::barrier() const {
  if (mpi_) MPI_Barrier(MPI_COMM_WORLD);
}

int StudyRanks::sum(int value) const {
  int out = value;
  if (mpi_) MPI_Allreduce(&value, &out, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  return out;
}

int StudyRanks::max(int value) const {
  int out = value;
  if (mpi_) MPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

bool StudyRanks::mpirun_without_mpi() const { return false; }

#else

StudyRanks::StudyRanks() = default;
StudyRanks::~StudyRanks() = default;
void StudyRanks::barrier() const {}
int StudyRanks::sum(int value) const { return value; }
int StudyRanks::max(int value) const { return value; }
bool StudyRanks::mpirun_without_mpi() const { return launched_by_mpirun(); }

#endif

}  // namespace sipdem::cli
