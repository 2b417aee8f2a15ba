// The MuJoCo adapter (engine_impl.hpp describes the scene and how MuJoCo solves the contact).
#include "engine_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "whirlbench/core/errors.hpp"

namespace whirlbench::engines::mujoco {

namespace {

constexpr const char* kXmlName = "whirlbench_scene.xml";

static_assert(sizeof(mjtNum) == sizeof(double), "the adapter needs MuJoCo's double mjtNum");

Variant parse_variant(const std::string& name) {
  if (name.empty() || name == "native") return Variant::native;
  if (name == "compensated") return Variant::compensated;
  if (name == kShippedVariant) return Variant::shipped;
  throw InvalidParameter("variant", name,
                         "\"native\" (the default: MuJoCo's own step, nothing edited), "
                         "\"compensated\" (the external load acts freely along the contact "
                         "normal) or \"shipped\" (MuJoCo's own contact and solver defaults)");
}

const char* to_text(Variant v) {
  return v == Variant::compensated ? "compensated"
         : v == Variant::shipped   ? kShippedVariant
                                   : "native";
}

// MuJoCo's XML reader keeps a process-wide copy of the last model (its own mutex guards it); the
// adapter serialises its loads as well, so that a VFS and its error buffer are never shared.
std::mutex g_load_mutex;

struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};

mjModel* load_xml(const std::string& xml) {
  const std::lock_guard<std::mutex> lock(g_load_mutex);
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);  // about 2 MB: never on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kXmlName, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("mujoco: could not create the scene's file in the VFS");
  }
  const int index = mj_findFileVFS(vfs.get(), kXmlName);
  if (index < 0) throw std::runtime_error("mujoco: the scene's file is missing from the VFS");
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(kXmlName, vfs.get(), error, static_cast<int>(sizeof error));
  if (m == nullptr) throw std::runtime_error(std::string("mujoco: mj_loadXML failed: ") + error);
  return m;
}

// The forward stages of mj_step for this model (no sensors, energy off; the mj_check* stages,
// which reset the state on overflow with a warning written to a log file, are replaced by the
// adapter's own blow-up test): positions, collisions and constraints; velocities and reference
// accelerations; the smooth acceleration a0; with `compensate`, J a0 added to the normal row of
// each contact (engine_impl.hpp); the constraint solve.
void forward_stages(const mjModel* m, mjData* d, bool compensate) {
  mj_fwdPosition(m, d);
  mj_fwdVelocity(m, d);
  mj_fwdActuation(m, d);
  mj_fwdAcceleration(m, d);
  if (compensate) {
    const int nv = m->nv;
    for (int i = 0; i < d->ncon; ++i) {
      const int row = d->contact[i].efc_address;  // the normal row; the friction rows follow
      if (row < 0) continue;                      // excluded contact
      const mjtNum* J = d->efc_J + static_cast<std::ptrdiff_t>(row) * nv;  // dense Jacobian
      double Ja0 = 0.0;
      for (int j = 0; j < nv; ++j) Ja0 += J[j] * d->qacc_smooth[j];
      d->efc_aref[row] += Ja0;
    }
  }
  mj_fwdConstraint(m, d);
}

bool finite3(const mjtNum* v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

std::string mujoco_version() {
  return mj_versionString();
}

NativeScene::~NativeScene() {
  if (data != nullptr) mj_deleteData(data);
  if (model != nullptr) mj_deleteModel(model);
}

std::unique_ptr<NativeScene> build_native_scene(const Scene& scene, double time_step,
                                                const UnitSpringDamper& contact,
                                                int solver_iterations, bool mujoco_defaults) {
  install_bore_collider();
  const double M = scene.mass, r = scene.disk_radius, R = scene.bore_radius;
  const double mu = scene.friction;
  const int condim = mu > 0.0 ? 3 : 1;
  const double armature = kSpinInertiaFactor * M * r * r;
  const double disk_inertia = 0.5 * M * r * r;  // about z; the hinge's armature dominates
  const double d = kImpedance;
  std::ostringstream solref, solimp, friction;
  solref << exact_text(-contact.stiffness) << " " << exact_text(-contact.damping);
  solimp << exact_text(d) << " " << exact_text(d) << " " << exact_text(kImpedanceWidth) << " 0.5 2";
  friction << exact_text(std::max(mu, mjMINMU)) << " 0 0";
  std::ostringstream contact_attributes, options;
  if (mujoco_defaults) {
    // Variant "shipped": only the friction coefficient (MuJoCo's default torsional and rolling
    // coefficients, unused at condim 3); solref, solimp, margin and gap at MuJoCo's defaults.
    friction.str("");
    friction << exact_text(std::max(mu, mjMINMU)) << " 0.005 0.0001";
    contact_attributes << " condim=\"" << condim << "\" friction=\"" << friction.str() << "\"";
    options << "  <option timestep=\"" << exact_text(time_step) << "\" gravity=\"0 0 0\">\n";
  } else {
    contact_attributes << " condim=\"" << condim << "\" friction=\"" << friction.str()
                       << "\" solref=\"" << solref.str() << "\" solimp=\"" << solimp.str()
                       << "\" margin=\"0\" gap=\"0\" contype=\"1\" conaffinity=\"1\"";
    options << "  <option timestep=\"" << exact_text(time_step)
            << "\" gravity=\"0 0 0\" integrator=\"Euler\" cone=\"elliptic\" solver=\"Newton\""
            << " jacobian=\"dense\" impratio=\"1\" iterations=\"" << solver_iterations
            << "\" tolerance=\"" << exact_text(kSolverTolerance) << "\">\n";
  }
  std::ostringstream xml;
  xml << "<mujoco model=\"whirlbench_disk_in_bore\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << options.str() << "    <flag energy=\"disable\"/>\n"
      << "  </option>\n"
      << "  <size nconmax=\"8\" njmax=\"24\"/>\n"
      << "  <worldbody>\n"
      << "    <geom name=\"" << kBoreGeomName << "\" type=\"cylinder\" size=\"" << exact_text(R)
      << " " << exact_text(0.2 * r) << "\"" << contact_attributes.str() << "/>\n"
      << "    <body name=\"disk\" pos=\"0 0 0\">\n"
      << "      <inertial pos=\"0 0 0\" mass=\"" << exact_text(M) << "\" diaginertia=\""
      << exact_text(0.5 * disk_inertia) << " " << exact_text(0.5 * disk_inertia) << " "
      << exact_text(disk_inertia) << "\"/>\n"
      << "      <joint name=\"x\" type=\"slide\" axis=\"1 0 0\" damping=\"0\"/>\n"
      << "      <joint name=\"y\" type=\"slide\" axis=\"0 1 0\" damping=\"0\"/>\n"
      << "      <joint name=\"spin\" type=\"hinge\" axis=\"0 0 1\" damping=\"0\" armature=\""
      << exact_text(armature) << "\"/>\n"
      << "      <geom name=\"disk\" type=\"sphere\" size=\"" << exact_text(r) << "\""
      << contact_attributes.str() << "/>\n"
      << "    </body>\n"
      << "  </worldbody>\n"
      << "</mujoco>\n";

  auto ns = std::make_unique<NativeScene>();
  ns->model = load_xml(xml.str());
  mjModel* m = ns->model;
  ns->disk_body = mj_name2id(m, mjOBJ_BODY, "disk");
  ns->disk_geom = mj_name2id(m, mjOBJ_GEOM, "disk");
  ns->bore_geom = mj_name2id(m, mjOBJ_GEOM, kBoreGeomName);
  if (ns->disk_body < 0 || ns->disk_geom < 0 || ns->bore_geom < 0 || m->nv != 3) {
    throw std::runtime_error("mujoco: the loaded model lacks the disk or the bore");
  }
  // The exact numbers, whatever the XML round trip did to them.
  m->opt.timestep = time_step;
  for (int g : {ns->disk_geom, ns->bore_geom}) {
    m->geom_friction[3 * g] = std::max(mu, mjMINMU);
    if (mujoco_defaults) continue;  // MuJoCo's own solref and solimp
    m->geom_solref[mjNREF * g] = -contact.stiffness;
    m->geom_solref[mjNREF * g + 1] = -contact.damping;
    m->geom_solimp[mjNIMP * g] = d;
    m->geom_solimp[mjNIMP * g + 1] = d;
  }
  if (m->body_mass[ns->disk_body] != M) {
    throw std::runtime_error("mujoco: the disk's mass did not survive the XML round trip");
  }
  // The normal row's regulariser is R = (1 - d)/d * diagApprox with diagApprox the two bodies'
  // body_invweight0 (the world's is 0). MuJoCo sets the disk's to the mean of its translational
  // inverse-inertia diagonal at qpos0, (1/M + 1/M + 0)/3 here (no z motion); the exact A of a
  // normal row through the disk's centre is 1/M, so that J a = (1 - d) J a0 + d aref holds
  // exactly (engine_impl.hpp).
  // Variant "shipped" keeps MuJoCo's own value.
  if (!mujoco_defaults) m->body_invweight0[2 * ns->disk_body] = 1.0 / M;

  ns->data = mj_makeData(m);
  if (ns->data == nullptr) throw std::runtime_error("mujoco: mj_makeData failed");
  mjData* dd = ns->data;
  const InitialState& s0 = scene.initial;
  const double c = std::cos(s0.theta), s = std::sin(s0.theta);
  dd->qpos[0] = s0.rho * c;
  dd->qpos[1] = s0.rho * s;
  dd->qpos[2] = 0.0;
  // v = rho_dot e_rho + rho theta_dot e_theta, e_rho = (c, s), e_theta = (-s, c).
  const double v_theta = s0.rho * s0.theta_dot;
  dd->qvel[0] = s0.rho_dot * c - v_theta * s;
  dd->qvel[1] = s0.rho_dot * s + v_theta * c;
  dd->qvel[2] = scene.spin;
  return ns;
}

// The bending load and the imposed spin, from the state at the start of the step.
void apply_bending_and_spin(const Scene& scene, mjData* d) {
  // Paper eqs 1-2 in Cartesian form (Scene::bending_force).
  const PlanarForce f = scene.bending_force(d->qpos[0], d->qpos[1], d->qvel[0], d->qvel[1]);
  d->qfrc_applied[0] = f.x;
  d->qfrc_applied[1] = f.y;
  d->qfrc_applied[2] = 0.0;
  d->qvel[2] = scene.spin;
}

void compensated_step(const mjModel* m, mjData* d) {
  forward_stages(m, d, true);
  mj_Euler(m, d);
}

MujocoEngine::~MujocoEngine() = default;

namespace {

// The engine's description, fixed for the adapter's life (EngineAdapter::info()).
EngineInfo engine_info() {
  EngineInfo i;
  i.name = "mujoco";
  i.version = mujoco_version();
  i.precision = sizeof(mjtNum) == sizeof(double) ? "float64" : "float32";
  // Not Coulomb (both variants): MuJoCo 2.2's friction rows take the normal row's damping as
  // their velocity reference (gradual sticking, a steady slip while rolling) and its soft
  // elliptic cone pushes a sliding disk off the wall (engine_impl.hpp, "Friction"; the
  // limitations below).
  const Capabilities soft_friction{.coulomb_friction = false};
  i.variants = {
      {"native", "MuJoCo's own constraint dynamics with the scene's solref/solimp", soft_friction},
      {"compensated",
       "adds J a0 to the normal reference acceleration so the bending load acts in full",
       soft_friction},
      {std::string(kShippedVariant),
       "MuJoCo's own defaults: solref (0.02, 1), solimp (0.9, 0.95, 0.001, 0.5, 2), pyramidal "
       "cone, Newton, 100 iterations",
       Capabilities{.coulomb_friction = false, .engine_defaults = true}},
  };  // the first is the default
  i.limitations = {
      "no faceted bore: MuJoCo collides meshes as their convex hulls, so a hollow mesh of the "
      "bore would be a solid cylinder; only the exact analytic bore (a collider installed in "
      "MuJoCo's process-wide collision table for sphere-cylinder pairs whose cylinder is named "
      "whirlbench_bore; other pairs keep MuJoCo's own function)",
      "friction (every variant): MuJoCo 2.2's friction rows use the normal row's damping as "
      "their velocity reference, so sticking is gradual (slip decays as exp(-b t), "
      "b = c/M), not Coulomb's stop within a step, and a rolling disk carries a small steady slip",
      "sliding friction couples back into the normal row through MuJoCo's soft cone "
      "(a separating push of about mu b |slip| per unit mass): in sliding contact the penetration "
      "can vanish while a normal force is reported, so sustained sliding contact chatters on the "
      "wall before it is lost",
      "native variant: the external load (bending spring) acts along the contact normal with "
      "the weight 1 - d = 1e-4 only, so rolling penetration and the release of contact differ "
      "from a Kelvin-Voigt wall; the compensated variant adds J a0 to the normal "
      "reference acceleration to undo this",
      "shipped variant: MuJoCo's own contact and solver defaults (solref 0.02 1, solimp 0.9 "
      "0.95 0.001 0.5 2, pyramidal cone, Newton solver, 100 iterations, tolerance 1e-8), only "
      "the friction coefficient set: a critically damped contact with a 0.02 s time constant, "
      "not the scene's stiffness and damping (the contact mapping and solver_iterations do not "
      "apply), measured beside the matched variants and not expected to match the reference. "
      "Its wall, M/(0.02 s)^2 = 2500 N/m per kg of disk, is 400 times softer than the scene's at "
      "kappa = 1e4, so the observer's tunnelling bound, drawn from the scene's stiffness, marks "
      "most of its runs unhealthy",
      "explicit contact: forces from the start-of-step state (symplectic Euler), so the "
      "textbook mapping and the matched mapping differ from ODE's and Bullet's",
      "spin imposed by a hinge armature of 1e12 M r^2 reset to omega before every step",
      "bending force explicit: evaluated from the state at the start of each step",
  };
  i.thread_safe = true;  // one mjModel/mjData per instance; the collider reads only its arguments
  return i;
}

}  // namespace

MujocoEngine::MujocoEngine() : EngineAdapter(engine_info()) {}

void MujocoEngine::reset(const Scene& scene, const EngineSettings& settings) {
  validate(scene);
  const Variant variant = parse_variant(settings.variant);
  const double h = checked_time_step(scene, settings);
  require_solver_iterations(settings);
  if (settings.bore == BoreKind::faceted) {
    throw UnsupportedFeature(
        "mujoco: no faceted bore. MuJoCo collides a mesh as its convex hull, so a hollow mesh of "
        "the bore would collide as a solid cylinder; use the exact bore");
  }
  const UnitSpringDamper contact = unit_spring_damper(settings.mapping, scene.contact_stiffness,
                                                      scene.contact_damping, scene.mass, h);
  if (!std::isfinite(contact.stiffness) || !std::isfinite(contact.damping)) {
    throw InvalidParameter("time_step", h, "a step for which the contact's k and b are finite");
  }

  native_ = build_native_scene(scene, h, contact, settings.solver_iterations,
                               variant == Variant::shipped);
  start_run(scene, settings, h);
  variant_ = variant;
  contact_ = contact;
  // The sample at reset: MuJoCo's own solve at the initial state (contacts, forces), exactly what
  // the first step will use, so that a run started in contact is seen in contact from its first
  // sample, as the reference engine reports it.
  apply_loads();
  forward_stages(native_->model, native_->data, variant_ == Variant::compensated);
  update_sample();
}

void MujocoEngine::apply_loads() {
  apply_bending_and_spin(scene_, native_->data);
}

void MujocoEngine::step() {
  if (!native_) throw std::logic_error("mujoco: step() before reset()");
  if (!count_step()) return;
  mjData* d = native_->data;
  if (!within_guard(d->qpos[0], d->qpos[1], 0.0, d->qvel[0], d->qvel[1], 0.0)) return;
  apply_loads();
  forward_stages(native_->model, d, variant_ == Variant::compensated);
  mj_Euler(native_->model, d);
  update_sample();
}

// Observation: the state at the end of the last step (or at reset), with the contacts and forces
// MuJoCo used for that step (found and solved at its start). The force on the disk is the
// negative of the contact-frame force (the frame's normal points from the disk to the wall):
// normal force N = f_n, friction along +theta = -f_t1 (the first tangent is e_theta, bore.hpp).
void MujocoEngine::update_sample() {
  Sample s = new_sample();
  const mjModel* m = native_->model;
  const mjData* d = native_->data;
  if (!keep_finite(finite3(d->qpos) && finite3(d->qvel))) return;
  s.x = d->qpos[0];
  s.y = d->qpos[1];
  s.z = 0.0;  // no z motion: the disk has no such degree of freedom
  s.vx = d->qvel[0];
  s.vy = d->qvel[1];
  s.vz = 0.0;
  s.spin = d->qvel[2];
  s.tilt_rate = 0.0;
  double normal = 0.0, friction = 0.0;
  int points = 0;
  for (int i = 0; i < d->ncon; ++i) {
    if (d->contact[i].efc_address < 0) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    normal += f[0];
    if (d->contact[i].dim > 1) friction -= f[1];
    ++points;
  }
  if (!keep_finite(std::isfinite(normal) && std::isfinite(friction))) return;
  s.contact_points = points;
  s.normal_force = normal;
  s.friction_force = friction;
  s.penetration = exact_penetration(s.x, s.y, scene_.disk_radius, scene_.bore_radius);
  sample_ = s;
}

std::map<std::string, std::string> MujocoEngine::settings_used() const {
  std::map<std::string, std::string> u;
  u["engine"] = "mujoco";
  u["engine_version"] = mujoco_version();
  u["header_version"] = std::to_string(mjVERSION_HEADER);
  u["precision"] = sizeof(mjtNum) == sizeof(double) ? "float64" : "float32";
  u["variant"] = to_text(variant_);
  u["time_step"] = exact_text(time_step_);
  u["time_step_over_T"] = exact_text(time_step_ / scene_.contact_time_scale());
  u["mapping"] = to_string(settings_.mapping);
  u["bore"] = to_string(settings_.bore);
  u["effective_mass"] = exact_text(scene_.mass);
  u["contact_stiffness_scene"] = exact_text(scene_.contact_stiffness);
  u["contact_damping_scene"] = exact_text(scene_.contact_damping_coefficient());
  u["contact_stiffness_per_mass"] = exact_text(contact_.stiffness);
  u["contact_damping_per_mass"] = exact_text(contact_.damping);
  u["contact_stiffness_effective"] = exact_text(contact_.stiffness * scene_.mass);
  u["contact_damping_effective"] = exact_text(contact_.damping * scene_.mass);
  u["solref"] = exact_text(-contact_.stiffness) + " " + exact_text(-contact_.damping) + " (direct)";
  u["solimp"] = exact_text(kImpedance) + " " + exact_text(kImpedance) + " " +
                exact_text(kImpedanceWidth) + " 0.5 2";
  u["friction_mu"] = exact_text(scene_.friction);
  u["bending_force"] = "explicit, -M omegaB^2 p - 2 xi omegaB M v at the start of each step";
  u["spin_imposed"] = exact_text(scene_.spin);
  u["spin_armature"] =
      exact_text(kSpinInertiaFactor * scene_.mass * scene_.disk_radius * scene_.disk_radius);
  u["degrees_of_freedom"] = "slide x, slide y, hinge z";
  u["disk_geom"] = "sphere, radius " + exact_text(scene_.disk_radius);
  u["bore_collider"] =
      "mjCOLLISIONFUNC[sphere][cylinder] replaced: one point on the disk surface, radial normal";
  u["normal_load_compensation"] = variant_ == Variant::compensated
                                      ? "efc_aref(normal) += J qacc_smooth before the solve"
                                      : "none (MuJoCo's own reference acceleration)";
  u["steps"] = std::to_string(steps_);
  if (native_) {
    const mjModel* m = native_->model;
    const mjData* d = native_->data;
    u["timestep_model"] = exact_text(m->opt.timestep);
    u["integrator"] =
        m->opt.integrator == mjINT_EULER ? "Euler" : std::to_string(m->opt.integrator);
    u["cone"] = m->opt.cone == mjCONE_ELLIPTIC ? "elliptic" : "pyramidal";
    u["solver"] = m->opt.solver == mjSOL_NEWTON ? "Newton" : std::to_string(m->opt.solver);
    u["solver_iterations"] = std::to_string(m->opt.iterations);
    u["solver_tolerance"] = exact_text(m->opt.tolerance);
    u["impratio"] = exact_text(m->opt.impratio);
    u["condim"] = std::to_string(m->geom_condim[native_->disk_geom]);
    u["gravity"] = exact_text(m->opt.gravity[0]) + " " + exact_text(m->opt.gravity[1]) + " " +
                   exact_text(m->opt.gravity[2]);
    u["disk_body_invweight0"] = exact_text(m->body_invweight0[2 * native_->disk_body]);
    u["margin"] = exact_text(m->geom_margin[native_->disk_geom]);
    u["warnings_contactfull"] = std::to_string(d->warning[mjWARN_CONTACTFULL].number);
    u["warnings_cnstrfull"] = std::to_string(d->warning[mjWARN_CNSTRFULL].number);
  }
  u["blow_up_bound"] = guard_.text();
  if (variant_ == Variant::shipped && native_) {
    // What differs from the scene's matched contact: MuJoCo's defaults, read from the model.
    const mjModel* m = native_->model;
    const int g = native_->disk_geom;
    for (const char* k : {"contact_stiffness_per_mass", "contact_damping_per_mass",
                          "contact_stiffness_effective", "contact_damping_effective"}) {
      u.erase(k);
    }
    u["mapping"] = "not used: MuJoCo's default contact";
    u["contact_model"] = "MuJoCo defaults: only the friction coefficient set";
    u["solref"] = exact_text(m->geom_solref[mjNREF * g]) + " " +
                  exact_text(m->geom_solref[mjNREF * g + 1]) +
                  " (MuJoCo default: time constant (s), damping ratio)";
    std::string imp;
    for (int k = 0; k < mjNIMP; ++k) {
      if (k) imp += ' ';
      imp += exact_text(m->geom_solimp[mjNIMP * g + k]);
    }
    u["solimp"] = imp + " (MuJoCo default)";
    u["solver_iterations"] = std::to_string(m->opt.iterations) +
                             " (MuJoCo default; the solver_iterations setting does not apply)";
    u["jacobian"] = m->opt.jacobian == mjJAC_AUTO ? "auto" : std::to_string(m->opt.jacobian);
    // The wall those defaults make (mj_makeImpedance, MuJoCo 2.2: K = 1/(dmax^2 tc^2 zeta^2),
    // B = 2/(dmax tc), weighted by the impedance d = dmax beyond solimp's width): per unit mass
    // k = 1/(tc zeta)^2 and b = 2/tc, i.e. M/(tc zeta)^2 (N/m) and 2 M/tc (N s/m).
    const double tc = m->geom_solref[mjNREF * g], zeta = m->geom_solref[mjNREF * g + 1];
    if (tc > 0.0 && zeta > 0.0) {
      u["contact_stiffness_effective"] =
          exact_text(scene_.mass / (tc * tc * zeta * zeta)) + " (beyond solimp's width)";
      u["contact_damping_effective"] =
          exact_text(2.0 * scene_.mass / tc) + " (beyond solimp's width)";
    }
  }
  return u;
}

}  // namespace whirlbench::engines::mujoco
