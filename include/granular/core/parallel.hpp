#pragma once
// OpenMP helpers that also compile without OpenMP (then everything runs on one thread).
#ifdef _OPENMP
#include <omp.h>
#endif

namespace granular::parallel {

inline int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

inline int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

inline bool available() {
#ifdef _OPENMP
  return true;
#else
  return false;
#endif
}

} // namespace granular::parallel
