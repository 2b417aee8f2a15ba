// The scene built in Siconos (engine_impl.hpp describes it), shared by the adapter and the
// benchmark's bare loop. Siconos' native types: included only inside engines/siconos/.
#pragma once

#include <SiconosKernel.hpp>
#include <memory>

#include "bore.hpp"
#include "engine_impl.hpp"

namespace whirlbench::engines::siconos {

struct NativeScene {
  SP::LagrangianLinearTIDS disk;
  SP::SiconosVector velocity;  // disk->velocity(), the current v = (vx, vy, theta_dot)
  SP::SiconosVector position;  // disk->q()
  std::shared_ptr<ExactBoreRelation> relation;
  SP::NewtonImpactFrictionNSL law;
  SP::Interaction wall;
  SP::NonSmoothDynamicalSystem system;
  SP::MoreauJeanOSI integrator;
  SP::TimeDiscretisation discretisation;
  SP::FrictionContact problem;
  SP::TimeStepping simulation;
};

// Builds the disk, the wall and the time stepping for a scene, initialised at its initial state
// and spin: time step h (s), the one-step solver of settings.variant (and settings.
// solver_iterations sweeps for nsgs), the normal restitution X(eta) (eq 7 as corrected) from the
// scene's contact damping ratio, and TimeStepping's solver check (none: Siconos' own). The
// settings are taken as validated.
std::unique_ptr<NativeScene> build_native_scene(const Scene& scene, const EngineSettings& settings,
                                                double time_step,
                                                CheckSolverFPtr check_solver = nullptr);

}  // namespace whirlbench::engines::siconos
