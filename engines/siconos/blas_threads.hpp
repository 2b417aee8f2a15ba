// Siconos' one-step problems are 2 x 2 (one friction contact) and its dynamical system 3 x 3, but
// Debian links Siconos with the pthread build of OpenBLAS, whose thread pool is woken for these
// tiny BLAS/LAPACK calls and waits for it with sched_yield: about one yield per step, so that on
// loaded cores a step waits for the scheduler (8 ms wall against 91 us CPU per step at a load
// average of 20), and the pool's threads spin. One BLAS thread removes both
// (`whirlbench_benchmark_siconos`, on loaded cores: 22.6 us CPU per Lemke step before, 9.8 us
// after).
#pragma once

namespace whirlbench::engines::siconos {

// Sets every OpenBLAS copy already loaded in the process (libopenblas.so.0 and Debian's OpenBLAS
// libblas.so.3 / liblapack.so.3, each with its own thread pool) to one thread, once per process.
// Does nothing when the BLAS is not OpenBLAS. Returns the number of libraries set.
int use_one_blas_thread();

}  // namespace whirlbench::engines::siconos
