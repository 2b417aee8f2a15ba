// The crossing of an event function on a Boost.Odeint dense-output solution, located to full
// double precision: shared by the core suites' independent numerical references (Boost headers).
#pragma once

#include <boost/math/tools/toms748_solve.hpp>
#include <cstdint>

namespace whirlbench::test {

// The root of g(x(t)) in [t0, t1], where g(x(t0)) = g0 and g(x(t1)) = g1 have opposite signs,
// on the solution the dense-output stepper holds over that interval: TOMS 748 to 50 bits (full
// double precision) in at most max_iterations evaluations; the midpoint of the final bracket.
template <class Dense, class G>
double dense_output_root(Dense& dense, G g, double t0, double t1, double g0, double g1,
                         std::uintmax_t max_iterations) {
  auto on_solution = [&](double t) {
    typename Dense::state_type x;
    dense.calc_state(t, x);
    return g(x);
  };
  const auto r = boost::math::tools::toms748_solve(
      on_solution, t0, t1, g0, g1, boost::math::tools::eps_tolerance<double>(50), max_iterations);
  return 0.5 * (r.first + r.second);
}

}  // namespace whirlbench::test
