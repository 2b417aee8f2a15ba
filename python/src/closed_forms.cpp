// The paper's closed forms as numpy functions over arrays with broadcasting. Each loop calls the
// core function element by element (no second implementation) with the GIL released; a bad element
// raises InvalidParameter (ValueError) naming its index, value and the valid range.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "common.hpp"
#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/precession.hpp"

namespace whirlbench::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <typename Fn>
py::object unary(const py::object& x, Fn f) {
  Broadcast<1> b({as_array(x)});
  auto out = b.output<double>();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    b.parallel_for_each(
        [&] { return [&](py::ssize_t i, const std::array<double, 1>& v) { o[i] = f(v[0]); }; });
  }
  return finish(out);
}

FlightMethod parse_method(const std::string& text) {
  if (text == "exact") return FlightMethod::exact;
  if (text == "appendix-b" || text == "appendix_b") return FlightMethod::appendix_b;
  if (text == "appendix-b-printed" || text == "appendix_b_printed") {
    return FlightMethod::appendix_b_printed;
  }
  throw InvalidParameter("method", "'" + text + "'", "exact | appendix-b | appendix-b-printed");
}

py::object restitution(const py::object& eta) {
  return unary(eta, [](double e) { return restitution_coefficient(e); });
}

py::object duration(const py::object& eta) {
  return unary(eta, [](double e) { return contact_duration(e); });
}

py::tuple impact_law(const py::object& mu, const py::object& eta, const py::object& u,
                     const py::object& v) {
  Broadcast<4> b({as_array(mu), as_array(eta), as_array(u), as_array(v)});
  auto up = b.output<double>(), vp = b.output<double>();
  auto regime = b.output<std::int8_t>();
  double* pu = up.mutable_data();
  double* pv = vp.mutable_data();
  std::int8_t* pr = regime.mutable_data();
  {
    py::gil_scoped_release release;
    b.parallel_for_each([&] {
      // apply_impact_law is its checks plus apply_impact_law_with_restitution(mu, X(eta), ...):
      // X is computed again only when eta changes (one exp and atan2 saved per point), the
      // checks are core's, so the results are those of apply_impact_law bit for bit.
      return [&, eta = kNaN, X = 0.0](py::ssize_t i, const std::array<double, 4>& x) mutable {
        if (!(x[1] == eta)) {
          const ImpactOutcome o = apply_impact_law(x[0], x[1], x[2], x[3]);
          X = restitution_coefficient(x[1]);
          eta = x[1];
          pu[i] = o.u_plus;
          pv[i] = o.v_plus;
          pr[i] = static_cast<std::int8_t>(o.regime);
          return;
        }
        require_in_range("mu", x[0], 0.0, kInf, true, false);
        require_in_range("u_minus", x[2], 0.0, kInf, true, false);
        require_finite("v_minus", x[3]);
        const ImpactOutcome o = apply_impact_law_with_restitution(x[0], X, x[2], x[3]);
        pu[i] = o.u_plus;
        pv[i] = o.v_plus;
        pr[i] = static_cast<std::int8_t>(o.regime);
      };
    });
  }
  return py::make_tuple(finish(up), finish(vp), finish(regime));
}

py::tuple flight(const py::object& xi, const py::object& omega_bar, const py::object& u,
                 const py::object& v, const std::string& method_text) {
  const FlightMethod method = parse_method(method_text);
  Broadcast<4> b({as_array(xi), as_array(omega_bar), as_array(u), as_array(v)});
  auto impact = b.output<bool>();
  auto tau = b.output<double>(), um = b.output<double>(), vm = b.output<double>(),
       dth = b.output<double>();
  auto evaluable = b.output<bool>();
  bool* pi = impact.mutable_data();
  bool* pe = evaluable.mutable_data();
  double* pt = tau.mutable_data();
  double* pu = um.mutable_data();
  double* pv = vm.mutable_data();
  double* pd = dth.mutable_data();
  {
    py::gil_scoped_release release;
    b.parallel_for_each(
        [&] {
          return [&](py::ssize_t i, const std::array<double, 4>& x) {
            const FlightOutcome o = flight_map(x[0], x[1], x[2], x[3], method);
            pe[i] = o.evaluable;
            pi[i] = o.evaluable && o.impact;
            if (pi[i]) {
              pt[i] = o.tau;
              pu[i] = o.u_minus;
              pv[i] = o.v_minus;
              pd[i] = o.dtheta;
            } else {  // no next impact (or not evaluable): the flags say so, the values are NaN
              pt[i] = pu[i] = pv[i] = pd[i] = kNaN;
            }
          };
        },
        0, 1 << 12);
  }
  if (method == FlightMethod::appendix_b_printed) {
    return py::make_tuple(finish(impact), finish(tau), finish(um), finish(vm), finish(dth),
                          finish(evaluable));
  }
  return py::make_tuple(finish(impact), finish(tau), finish(um), finish(vm), finish(dth));
}

py::object limit(const py::object& mu, const py::object& xi) {
  Broadcast<2> b({as_array(mu), as_array(xi)});
  auto out = b.output<double>();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    b.parallel_for_each([&] {
      return [&](py::ssize_t i, const std::array<double, 2>& x) {
        const auto lim = precession_limit(x[0], x[1]);
        o[i] = lim ? *lim : kInf;  // mu = 0: no spin holds rolling (the limit is unbounded)
      };
    });
  }
  return finish(out);
}

py::object threshold(const py::object& mu, const py::object& xi, const py::object& kappa) {
  Broadcast<3> b({as_array(mu), as_array(xi), as_array(kappa)});
  auto out = b.output<double>();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    b.for_each([&](py::ssize_t i, const std::array<double, 3>& x) {
      const auto th = rolling_threshold_finite_stiffness(x[0], x[1], x[2]);
      o[i] = th ? *th : kInf;
    });
  }
  return finish(out);
}

py::object omega_bar_of_tau(const py::object& mu, const py::object& xi, const py::object& omega_bar,
                            const py::object& Omega0, const py::object& tau) {
  Broadcast<5> b(
      {as_array(mu), as_array(xi), as_array(omega_bar), as_array(Omega0), as_array(tau)});
  auto out = b.output<double>();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    // The evolution depends on (mu, xi, omega_bar, Omega0) only: computed again when they change.
    b.parallel_for_each([&] {
      return [&, key = std::array<double, 4>{kNaN, kNaN, kNaN, kNaN}, e = PrecessionEvolution{}](
                 py::ssize_t i, const std::array<double, 5>& x) mutable {
        if (!(x[0] == key[0] && x[1] == key[1] && x[2] == key[2] && x[3] == key[3])) {
          e = precession_evolution(x[0], x[1], x[2], x[3]);
          key = {x[0], x[1], x[2], x[3]};
        }
        require_in_range("tau", x[4], 0.0, kInf, true, false);
        const auto w = e.Omega_bar_at(x[4]);
        o[i] = w ? *w : kNaN;  // NaN: contact was lost before tau (documented, not bad input)
      };
    });
  }
  return finish(out);
}

py::dict evolution(double mu, double xi, double omega_bar, double Omega0) {
  const PrecessionEvolution e = precession_evolution(mu, xi, omega_bar, Omega0);
  py::list phases;
  for (const PrecessionPhase& ph : e.phases) {
    phases.append(py::dict("law"_a = ph.law, "tau_begin"_a = ph.tau_begin, "tau_end"_a = ph.tau_end,
                           "Omega_bar_begin"_a = ph.Omega_bar_begin,
                           "Omega_bar_end"_a = ph.Omega_bar_end));
  }
  return py::dict("case"_a = to_string(e.precession_case), "end"_a = to_string(e.end),
                  "tau_end"_a = e.tau_end, "phases"_a = phases);
}

}  // namespace

void bind_closed_forms(py::module_& m) {
  m.def("restitution", &restitution, py::arg("eta"),
        R"doc(Coefficient of restitution X(eta) = u+/u- of the Kelvin-Voigt contact released at
zero force (eq 7, corrected to the branch-free form valid on 0 <= eta < 1:
X = exp(-eta phi / sqrt(1 - eta^2)), phi = atan2(2 eta sqrt(1 - eta^2), 2 eta^2 - 1)).

eta: contact damping ratio (dimensionless), array-like, 0 <= eta < 1.
Returns X (dimensionless), broadcast like numpy. A bad element raises InvalidParameter
(ValueError) naming its index, value and the valid range.)doc");
  m.def("contact_duration", &duration, py::arg("eta"),
        R"doc(Contact duration tau_I in units of sqrt(M/K) (eq 25, corrected: the printed form
lacks the factor 1/sqrt(1 - eta^2)): tau_I = phi / sqrt(1 - eta^2). Multiply by sqrt(M/K) for
seconds. eta: array-like in [0, 1). Bad elements raise InvalidParameter (ValueError).)doc");
  m.def("impact_law", &impact_law, py::arg("mu"), py::arg("eta"), py::arg("u"), py::arg("v"),
        R"doc(The impact map (u-, v-) -> (u+, v+) of eqs 7-10, with q = mu (1 + X) u-.

mu: Coulomb friction (>= 0); eta: contact damping ratio in [0, 1); u: normal speed before the
impact, / (r |omega|), >= 0; v: tangential velocity before the impact, / (r |omega|), rolling is
v = 1. All array-like, broadcast together.
Returns (u_plus, v_plus, regime): u+ = X u- (eq 7), v+ from eq 8 (reverse slip, v- < 1 - q:
v+ = v- + q), eq 9 (stick, 1 - q <= v- <= 1 + q: v+ = 1) or eq 10 (forward slip: v+ = v- - q);
regime is an int8 code: REVERSE_SLIP = 0, STICK = 1, FORWARD_SLIP = 2 (names in REGIMES).
A bad element raises InvalidParameter (ValueError) naming its index.)doc");
  m.def("flight_map", &flight, py::arg("xi"), py::arg("omega_bar"), py::arg("u"), py::arg("v"),
        py::arg("method") = "exact",
        R"doc(The flight map from just after an impact at the wall (u+, v+) to just before the next
(eq 11 at xi = 0; the damped flight in closed form; Appendix B).

xi: bending damping ratio in [0, 1); omega_bar = r |omega| / ((R - r) omegaB) > 0; u: normal speed
just after the impact (inward), / (r |omega|), >= 0; v: tangential velocity, / (r |omega|).
method: "exact" (closed-form damped oscillator, default), "appendix-b" (the corrected appendix,
exact too), "appendix-b-printed" (as printed, evaluated literally where it can be).
Returns (impact, tau, u_minus, v_minus, dtheta): impact (bool) False when the flight never
returns to the wall (loss of contact), then tau, u_minus, v_minus, dtheta are NaN; tau is the
scaled flight time (1/omegaB), u_minus, v_minus / (r |omega|), dtheta the azimuth travelled (rad).
"appendix-b-printed" adds a sixth array, evaluable (False where the printed formulas cannot be
evaluated; impact is then False and the values NaN). Bad elements raise InvalidParameter.)doc");
  m.def("precession_limit", &limit, py::arg("mu"), py::arg("xi"),
        R"doc(The precession limit (eq 20): omega_bar_lim = xi/mu + sqrt(1 + (xi/mu)^2), the least
scaled spin omega_bar that holds rolling precession. mu >= 0 (mu = 0 gives inf: no spin holds
rolling without friction), 0 <= xi < 1; array-like, broadcast. Bad elements raise
InvalidParameter (ValueError).)doc");
  m.def("rolling_threshold", &threshold, py::arg("mu"), py::arg("xi"), py::arg("kappa"),
        R"doc(The rolling threshold at finite contact stiffness kappa = K/(M omegaB^2): the least
omega_bar with a friction margin for steady rolling at the static penetration; tends to eq 20 as
kappa -> inf with an O(1/kappa) shift. inf where none exists (mu = 0, or mu kappa /
sqrt(1 + kappa) <= 2 xi). Array-like, broadcast.)doc");
  m.def("Omega_bar", &omega_bar_of_tau, py::arg("mu"), py::arg("xi"), py::arg("omega_bar"),
        py::arg("Omega0"), py::arg("tau"),
        R"doc(The scaled orbital rate Omega_bar(tau) = theta'/omegaB in continuous contact from
Omega_bar(0) = Omega0 (eqs 22-24 corrected: time enters as mu beta tau; the friction sign follows
the slip), piecewise through every phase: omega_bar once rolling, NaN after contact is lost (the
loss time itself still gives |Omega_bar| = 1).

mu >= 0; 0 <= xi < 1; omega_bar > 0 the scaled spin; Omega0 finite; tau >= 0 scaled time
(1/omegaB). Array-like, broadcast. Bad elements raise InvalidParameter (ValueError).
precession_evolution() gives the case and the phases.)doc");
  m.def("precession_evolution", &evolution, py::arg("mu"), py::arg("xi"), py::arg("omega_bar"),
        py::arg("Omega0"),
        R"doc(Section 4's evolution from Omega_bar_0 (eqs 22-24 corrected): a dict with "case"
(a_rolling, b_above_spin, c_rising_to_rolling, d_falling_to_loss, ...), "end" (rolling,
loss_of_contact, none), "tau_end" (scaled time, inf when neither happens) and "phases" (law,
tau_begin, tau_end, Omega_bar_begin, Omega_bar_end).)doc");
}

}  // namespace whirlbench::python
