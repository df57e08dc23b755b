#pragma once
// One OpenMP thread for the scope of a test whose world holds a few hosts: a fork/join
// per stage costs far more than the work (and on a loaded machine the spin-waits make it
// orders of magnitude slower). Results do not depend on the thread count, so this changes
// only the run time.
#include <omp.h>

namespace sipdem {

struct SingleThread {
  int saved = omp_get_max_threads();
  SingleThread() { omp_set_num_threads(1); }
  ~SingleThread() { omp_set_num_threads(saved); }
  SingleThread(const SingleThread&) = delete;
  SingleThread& operator=(const SingleThread&) = delete;
};

}  // namespace sipdem
