#pragma once
// The ranks of `mpirun -np K sipdem study ...`: cases are spread over them and rank 0
// aggregates. MPI is optional at build time (SIPDEM_HAVE_MPI); without it, or when the
// program was not started by mpirun, there is one rank and these calls do nothing.
namespace sipdem::cli {

class StudyRanks {
 public:
  StudyRanks();   // initialises MPI if this process is one of mpirun's ranks
  ~StudyRanks();  // finalises it
  StudyRanks(const StudyRanks&) = delete;
  StudyRanks& operator=(const StudyRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  void barrier() const;
  int sum(int value) const;  // over all ranks, known to all
  int max(int value) const;  // over all ranks, known to all
  // Started by mpirun, but built without MPI: every process would run every case.
  bool mpirun_without_mpi() const;

 private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
};

}  // namespace sipdem::cli
