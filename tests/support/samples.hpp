// Synthetic engine samples for the observer's suites: a sample from a chosen state, and the
// observer's verdict on a whole stream.
#pragma once

#include <vector>

#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine.hpp"
#include "whirlbench/engines/observer.hpp"

namespace whirlbench::test {

// A sample at time t (s) of the disk centre at (x, y) (m) moving at (vx, vy) (m/s), spinning at
// the scene's spin, with no contact reported.
inline engines::Sample sample_at(const Scene& sc, double t, double x, double y, double vx,
                                 double vy) {
  engines::Sample s;
  s.time = t;
  s.x = x;
  s.y = y;
  s.vx = vx;
  s.vy = vy;
  s.spin = sc.spin;
  return s;
}

// The observer after it has been handed every sample of a stream, in order.
inline engines::Observer observe_stream(const Scene& sc, const std::vector<engines::Sample>& v,
                                        const engines::ObserverOptions& o = {}) {
  engines::Observer obs(sc, o);
  for (const engines::Sample& s : v) obs.add(s);
  return obs;
}

}  // namespace whirlbench::test
