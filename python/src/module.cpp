// The whirlbench._core extension: the Scene, the exception types, and the registration of the
// closed forms, the exact integrator and the engines (one file each).
#include <pybind11/stl.h>

#include <cmath>

#include "common.hpp"
#include "whirlbench/core/number_text.hpp"
#include "whirlbench/core/scene.hpp"

#ifdef WHIRLBENCH_PYTHON_HAVE_ENGINES
#include "whirlbench/engines/engine.hpp"
#endif

namespace whirlbench::python {

void bind_scene(py::module_& m) {
  py::class_<InitialState>(m, "InitialState",
                           "The disk centre's initial state, polar coordinates about the bore "
                           "centre (SI).")
      .def(py::init([](double rho, double theta, double rho_dot, double theta_dot) {
             return InitialState{rho, theta, rho_dot, theta_dot};
           }),
           py::arg("rho") = 0.0, py::arg("theta") = 0.0, py::arg("rho_dot") = 0.0,
           py::arg("theta_dot") = 0.0)
      .def_readwrite("rho", &InitialState::rho,
                     "distance of the disk centre from the bore centre (m)")
      .def_readwrite("theta", &InitialState::theta,
                     "azimuth (rad), positive in the rolling direction")
      .def_readwrite("rho_dot", &InitialState::rho_dot, "radial velocity (m/s), positive outward")
      .def_readwrite("theta_dot", &InitialState::theta_dot,
                     "angular velocity of the centre (rad/s), positive in the rolling direction")
      .def("__repr__", [](const InitialState& s) {
        return "InitialState(rho=" + exact_number_text(s.rho) +
               ", theta=" + exact_number_text(s.theta) +
               ", rho_dot=" + exact_number_text(s.rho_dot) +
               ", theta_dot=" + exact_number_text(s.theta_dot) + ")";
      });

  py::class_<Scene>(m, "Scene", R"doc(The disk-in-bore scene, SI units (core/scene.hpp).

Scene(mass=1.0, disk_radius=0.5, bore_radius=0.6, contact_stiffness=1e6, contact_damping=0.1,
      friction=0.2, spin=-4.0, bending_frequency=10.0, bending_damping=0.1, initial=None)

Fields: mass M (kg), disk_radius r (m), bore_radius R (m, > r), contact_stiffness K (N/m),
contact_damping eta (damping ratio in [0, 1), c = 2 eta sqrt(M K), eq 3), friction mu (>= 0),
spin omega (rad/s, negative by convention), bending_frequency omegaB (rad/s), bending_damping xi
(in [0, 1)), initial (InitialState, SI). The constructor validates: a bad field raises
whirlbench.InvalidParameter (a ValueError) with the message the command line prints, naming the
field, its value and the valid range. Fields may be changed afterwards; validate() checks again.
Scene.from_scaled(mu, eta, xi, omega_bar, kappa, radius_ratio) builds the documented SI scene.)doc")
      .def(py::init([](double mass, double disk_radius, double bore_radius,
                       double contact_stiffness, double contact_damping, double friction,
                       double spin, double bending_frequency, double bending_damping,
                       std::optional<InitialState> initial) {
             Scene s{.mass = mass,
                     .disk_radius = disk_radius,
                     .bore_radius = bore_radius,
                     .contact_stiffness = contact_stiffness,
                     .contact_damping = contact_damping,
                     .friction = friction,
                     .spin = spin,
                     .bending_frequency = bending_frequency,
                     .bending_damping = bending_damping};
             if (initial) s.initial = *initial;
             validate(s);
             return s;
           }),
           py::kw_only(), py::arg("mass") = 1.0, py::arg("disk_radius") = 0.5,
           py::arg("bore_radius") = 0.6, py::arg("contact_stiffness") = 1.0e6,
           py::arg("contact_damping") = 0.1, py::arg("friction") = 0.2, py::arg("spin") = -4.0,
           py::arg("bending_frequency") = 10.0, py::arg("bending_damping") = 0.1,
           py::arg("initial") = py::none())
      .def_static(
          "from_scaled",
          [](double mu, double eta, double xi, double omega_bar, double kappa, double radius_ratio,
             double mass, double gap, double bending_frequency) {
            ScaledParameters p{mu, eta, xi, omega_bar, kappa, radius_ratio};
            SiReference si{mass, gap, bending_frequency};
            return Scene::from_scaled(p, si);
          },
          R"doc(A scene from the paper's dimensionless groups and an SI reference.

mu: Coulomb friction (eqs 4-5); eta: contact damping ratio in [0, 1) (eq 3); xi: bending
damping ratio in [0, 1) (eqs 1-2); omega_bar = r |omega| / ((R - r) omegaB) > 0 (Section 4);
kappa = K / (M omegaB^2) > 0; radius_ratio = r / (R - r). The SI reference: mass M (kg),
gap R - r (m), bending_frequency omegaB (rad/s); defaults are the project's documented scene
(M = 1 kg, R - r = 0.1 m, omegaB = 10 rad/s). The spin is negative; the initial state is at rest
at the bore centre. Raises InvalidParameter (ValueError) for a bad group.)doc",
          py::kw_only(), py::arg("mu") = 0.2, py::arg("eta") = 0.1, py::arg("xi") = 0.1,
          py::arg("omega_bar") = 2.0, py::arg("kappa") = 1.0e4, py::arg("radius_ratio") = 5.0,
          py::arg("mass") = 1.0, py::arg("gap") = 0.1, py::arg("bending_frequency") = 10.0)
      .def_readwrite("mass", &Scene::mass, "M (kg)")
      .def_readwrite("disk_radius", &Scene::disk_radius, "r (m)")
      .def_readwrite("bore_radius", &Scene::bore_radius, "R (m), > r")
      .def_readwrite("contact_stiffness", &Scene::contact_stiffness, "K (N/m)")
      .def_readwrite("contact_damping", &Scene::contact_damping,
                     "eta, contact damping ratio in [0, 1) (eq 3)")
      .def_readwrite("friction", &Scene::friction, "mu, Coulomb friction, >= 0 (eqs 4-5)")
      .def_readwrite("spin", &Scene::spin, "omega (rad/s), negative by convention")
      .def_readwrite("bending_frequency", &Scene::bending_frequency, "omegaB (rad/s), > 0")
      .def_readwrite("bending_damping", &Scene::bending_damping,
                     "xi, bending damping ratio in [0, 1)")
      .def_readwrite("initial", &Scene::initial, "InitialState (SI) of the disk centre")
      .def(
          "validate", [](const Scene& s) { validate(s); },
          "Raises InvalidParameter (ValueError) naming the field, its value and the valid range.")
      .def_property_readonly("gap", &Scene::gap, "L = R - r (m)")
      .def_property_readonly("omega_bar", &Scene::omega_bar, "r |omega| / (L omegaB), scaled spin")
      .def_property_readonly("kappa", &Scene::kappa, "K / (M omegaB^2), scaled stiffness")
      .def_property_readonly("alpha", &Scene::alpha, "xi / mu (Section 4); inf when mu = 0")
      .def_property_readonly("beta", &Scene::beta, "sqrt(1 + alpha^2)")
      .def_property_readonly("radius_ratio", &Scene::radius_ratio, "r / L")
      .def_property_readonly("contact_damping_coefficient", &Scene::contact_damping_coefficient,
                             "c = 2 eta sqrt(M K) (N s/m)")
      .def_property_readonly("contact_time_scale", &Scene::contact_time_scale,
                             "T = pi sqrt(M / K) (s)")
      .def(
          "scaled",
          [](const Scene& s) {
            const ScaledParameters p = s.scaled();
            return py::dict("mu"_a = p.mu, "eta"_a = p.eta, "xi"_a = p.xi,
                            "omega_bar"_a = p.omega_bar, "kappa"_a = p.kappa,
                            "radius_ratio"_a = p.radius_ratio);
          },
          "The dimensionless groups: dict of mu, eta, xi, omega_bar, kappa, radius_ratio.")
      .def("__repr__", [](const Scene& s) {
        return "Scene(mass=" + exact_number_text(s.mass) +
               ", disk_radius=" + exact_number_text(s.disk_radius) +
               ", bore_radius=" + exact_number_text(s.bore_radius) +
               ", contact_stiffness=" + exact_number_text(s.contact_stiffness) +
               ", contact_damping=" + exact_number_text(s.contact_damping) +
               ", friction=" + exact_number_text(s.friction) +
               ", spin=" + exact_number_text(s.spin) +
               ", bending_frequency=" + exact_number_text(s.bending_frequency) +
               ", bending_damping=" + exact_number_text(s.bending_damping) + ")";
      });
}

}  // namespace whirlbench::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace whirlbench::python;
  m.doc() = "whirlbench's C++ core (pybind11): use the `whirlbench` package, not this module.";

  // whirlbench.InvalidParameter is a ValueError carrying parameter, value, valid_range (and, for
  // an element of an array call, index).
  static py::exception<whirlbench::InvalidParameter> invalid(m, "InvalidParameter",
                                                             PyExc_ValueError);
#ifdef WHIRLBENCH_PYTHON_HAVE_ENGINES
  static py::exception<whirlbench::engines::UnsupportedFeature> unsupported(m, "UnsupportedFeature",
                                                                            PyExc_RuntimeError);
#endif
  py::register_exception_translator([](std::exception_ptr p) {
    auto raise = [](const char* what, const std::string& parameter, const std::string& value,
                    const std::string& range, py::object index) {
      py::object e = py::handle(invalid.ptr())(what);
      e.attr("parameter") = parameter;
      e.attr("value") = value;
      e.attr("valid_range") = range;
      e.attr("index") = index;
      PyErr_SetObject(invalid.ptr(), e.ptr());
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ElementError& e) {
      raise(e.what(), e.parameter, e.value, e.valid_range, py::str(e.index));
    } catch (const whirlbench::InvalidParameter& e) {
      raise(e.what(), e.parameter(), e.value(), e.valid_range(), py::none());
#ifdef WHIRLBENCH_PYTHON_HAVE_ENGINES
    } catch (const whirlbench::engines::UnsupportedFeature& e) {
      PyErr_SetString(unsupported.ptr(), e.what());
#endif
    }
  });

  bind_scene(m);
  bind_closed_forms(m);
  bind_simulate(m);
  bind_engines(m);
}
