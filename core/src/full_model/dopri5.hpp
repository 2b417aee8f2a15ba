// The Dormand-Prince 5(4) method with its 4th-order dense output (Hairer, Norsett and Wanner,
// Solving ODEs I, 2nd ed., Section II.5 and II.6), written for the 4-component contact state of
// the full model. It performs the same arithmetic as Boost.Odeint's runge_kutta_dopri5 driven by
// its controlled and dense-output steppers (the same stages, the same order of the sums, the same
// error norm and step-size rule), so that the integration is the same to the last bit; written
// out for a fixed small state it avoids the generic layers (state buffers passed through
// resizers and algebras, a controlled stepper copied for every integration to an event).
//
// Error control (per component i, the step accepted when the largest ratio is <= 1):
//   |err_i| / (atol + rtol (|y_i| + |dt| |y'_i|)),   err = the difference of the 5th and 4th
// order solutions;
// after a rejected step dt *= max(0.9 err^(-1/3), 0.2); after an accepted one with err < 0.5,
// dt *= 0.9 max(err, 5^-5)^(-1/5); dt never exceeds max_dt.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace whirlbench::full_model_detail {

using Vec = std::array<double, 4>;

// Consecutive rejected steps after which the step-size control has failed (a right-hand side
// that is not finite, or a step driven below rounding): Boost.Odeint's bound, so that failures
// are reported where they were before.
constexpr int kMaxRejectedSteps = 500;

struct DopriTolerance {
  double atol = 1.0e-13, rtol = 1.0e-10;
  double max_dt = 0.0;  // 0: no limit
};

// One step attempt at a time; keeps the stages of the last attempt for the dense output.
class Dopri5 {
 public:
  explicit Dopri5(const DopriTolerance& tol = {}) : tol_(tol) {}

  const DopriTolerance& tolerance() const { return tol_; }

  // Tries a step of dt from (t, in) with in' = k1. Accepted: out, k7 = out', t += dt and dt the
  // next step's size; returns true. Rejected: dt reduced, returns false.
  template <class Rhs>
  bool try_step(const Rhs& f, const Vec& in, const Vec& k1, double& t, Vec& out, Vec& k7,
                double& dt) {
    if (tol_.max_dt != 0.0 && dt - tol_.max_dt > kEpsilon) {
      dt = tol_.max_dt;
      return false;
    }
    step(f, in, k1, out, k7, dt);
    // The error estimate (5th minus 4th order) and its norm relative to the tolerance.
    const double e1 = dt * kDc1, e3 = dt * kDc3, e4 = dt * kDc4, e5 = dt * kDc5, e6 = dt * kDc6,
                 e7 = dt * kDc7;
    const double dt_abs = std::abs(dt);
    double err = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double xe =
          e1 * k1[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] + e6 * k6_[i] + e7 * k7[i];
      const double r =
          std::abs(xe) / (tol_.atol + tol_.rtol * (std::abs(in[i]) + dt_abs * std::abs(k1[i])));
      err = std::max(err, r);
    }
    if (err > 1.0) {
      dt *= std::max(0.9 * std::pow(err, -1.0 / 3.0), 0.2);
      if (tol_.max_dt != 0.0) dt = std::min(dt, tol_.max_dt);
      return false;
    }
    t += dt;
    if (err < 0.5) {
      err = std::max(kMinErrorRatio, err);
      dt *= 0.9 * std::pow(err, -1.0 / 5.0);
      if (tol_.max_dt != 0.0) dt = std::min(dt, tol_.max_dt);
    }
    return true;
  }

  // The dense output at t in the step [t_old, t_new] from x_old (derivative k1) to the state
  // with derivative k7, using the stages of the last attempt (the accepted one).
  void calc_state(double t, Vec& x, const Vec& x_old, const Vec& k1, double t_old, const Vec& k7,
                  double t_new) const {
    const double dt = t_new - t_old;
    const double theta = (t - t_old) / dt;
    const double X1 = 5.0 * (2558722523.0 - 31403016.0 * theta) / 11282082432.0;
    const double X3 = 100.0 * (882725551.0 - 15701508.0 * theta) / 32700410799.0;
    const double X4 = 25.0 * (443332067.0 - 31403016.0 * theta) / 1880347072.0;
    const double X5 = 32805.0 * (23143187.0 - 3489224.0 * theta) / 199316789632.0;
    const double X6 = 55.0 * (29972135.0 - 7076736.0 * theta) / 822651844.0;
    const double X7 = 10.0 * (7414447.0 - 829305.0 * theta) / 29380423.0;
    const double theta_m_1 = theta - 1.0;
    const double theta_sq = theta * theta;
    const double A = theta_sq * (3.0 - 2.0 * theta);
    const double B = theta_sq * theta_m_1;
    const double C = theta_sq * theta_m_1 * theta_m_1;
    const double D = theta * theta_m_1 * theta_m_1;
    const double w1 = dt * (A * kC1 - C * X1 + D), w3 = dt * (A * kC3 + C * X3),
                 w4 = dt * (A * kC4 - C * X4), w5 = dt * (A * kC5 + C * X5),
                 w6 = dt * (A * kC6 - C * X6), w7 = dt * (B + C * X7);
    for (int i = 0; i < 4; ++i) {
      x[i] = x_old[i] + w1 * k1[i] + w3 * k3_[i] + w4 * k4_[i] + w5 * k5_[i] + w6 * k6_[i] +
             w7 * k7[i];
    }
  }

 private:
  static constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
  // The smallest error ratio the growth rule uses: it caps the growth at 0.9 * 5 per step.
  static inline const double kMinErrorRatio = std::pow(5.0, -5.0);
  // The tableau (a_ij, the 5th-order weights c_i and the differences dc_i to the 4th order).
  static constexpr double kB21 = 1.0 / 5.0;
  static constexpr double kB31 = 3.0 / 40.0, kB32 = 9.0 / 40.0;
  static constexpr double kB41 = 44.0 / 45.0, kB42 = -56.0 / 15.0, kB43 = 32.0 / 9.0;
  static constexpr double kB51 = 19372.0 / 6561.0, kB52 = -25360.0 / 2187.0,
                          kB53 = 64448.0 / 6561.0, kB54 = -212.0 / 729.0;
  static constexpr double kB61 = 9017.0 / 3168.0, kB62 = -355.0 / 33.0, kB63 = 46732.0 / 5247.0,
                          kB64 = 49.0 / 176.0, kB65 = -5103.0 / 18656.0;
  static constexpr double kC1 = 35.0 / 384.0, kC3 = 500.0 / 1113.0, kC4 = 125.0 / 192.0,
                          kC5 = -2187.0 / 6784.0, kC6 = 11.0 / 84.0;
  static constexpr double kDc1 = kC1 - 5179.0 / 57600.0, kDc3 = kC3 - 7571.0 / 16695.0,
                          kDc4 = kC4 - 393.0 / 640.0, kDc5 = kC5 - -92097.0 / 339200.0,
                          kDc6 = kC6 - 187.0 / 2100.0, kDc7 = -1.0 / 40.0;

  template <class Rhs>
  void step(const Rhs& f, const Vec& in, const Vec& k1, Vec& out, Vec& k7, double dt) {
    Vec x;
    const double a21 = dt * kB21;
    for (int i = 0; i < 4; ++i) x[i] = in[i] + a21 * k1[i];
    f(x, k2_, 0.0);
    const double a31 = dt * kB31, a32 = dt * kB32;
    for (int i = 0; i < 4; ++i) x[i] = in[i] + a31 * k1[i] + a32 * k2_[i];
    f(x, k3_, 0.0);
    const double a41 = dt * kB41, a42 = dt * kB42, a43 = dt * kB43;
    for (int i = 0; i < 4; ++i) x[i] = in[i] + a41 * k1[i] + a42 * k2_[i] + a43 * k3_[i];
    f(x, k4_, 0.0);
    const double a51 = dt * kB51, a52 = dt * kB52, a53 = dt * kB53, a54 = dt * kB54;
    for (int i = 0; i < 4; ++i) {
      x[i] = in[i] + a51 * k1[i] + a52 * k2_[i] + a53 * k3_[i] + a54 * k4_[i];
    }
    f(x, k5_, 0.0);
    const double a61 = dt * kB61, a62 = dt * kB62, a63 = dt * kB63, a64 = dt * kB64,
                 a65 = dt * kB65;
    for (int i = 0; i < 4; ++i) {
      x[i] = in[i] + a61 * k1[i] + a62 * k2_[i] + a63 * k3_[i] + a64 * k4_[i] + a65 * k5_[i];
    }
    f(x, k6_, 0.0);
    const double c1 = dt * kC1, c3 = dt * kC3, c4 = dt * kC4, c5 = dt * kC5, c6 = dt * kC6;
    for (int i = 0; i < 4; ++i) {
      out[i] = in[i] + c1 * k1[i] + c3 * k3_[i] + c4 * k4_[i] + c5 * k5_[i] + c6 * k6_[i];
    }
    f(out, k7, 0.0);
  }

  DopriTolerance tol_;
  Vec k2_{}, k3_{}, k4_{}, k5_{}, k6_{};
};

// Accepted steps one at a time, with the dense output over the last one (first same as last: the
// derivative at a step's end starts the next).
class DenseDopri5 {
 public:
  explicit DenseDopri5(const DopriTolerance& tol = {}) : stepper_(tol) {}

  void initialize(const Vec& y, double t, double dt) {
    x_cur_ = y;
    t_cur_ = t;
    dt_ = dt;
    deriv_ready_ = false;
  }

  template <class Rhs>
  std::pair<double, double> do_step(const Rhs& f) {
    if (!deriv_ready_) {
      f(x_cur_, k_cur_, t_cur_);
      deriv_ready_ = true;
    }
    t_old_ = t_cur_;
    int attempts = 0;
    Vec x_new, k_new;
    bool accepted = false;
    do {
      accepted = stepper_.try_step(f, x_cur_, k_cur_, t_cur_, x_new, k_new, dt_);
      if (attempts++ >= kMaxRejectedSteps) {
        throw std::runtime_error(
            "full model: the contact-phase step size control failed (no acceptable step)");
      }
    } while (!accepted);
    x_old_ = x_cur_;
    k_old_ = k_cur_;
    x_cur_ = x_new;
    k_cur_ = k_new;
    return {t_old_, t_cur_};
  }

  void calc_state(double t, Vec& x) const {
    stepper_.calc_state(t, x, x_old_, k_old_, t_old_, k_cur_, t_cur_);
  }

  const Vec& current_state() const { return x_cur_; }
  const Vec& previous_state() const { return x_old_; }
  double current_time() const { return t_cur_; }
  double previous_time() const { return t_old_; }
  double current_time_step() const { return dt_; }
  const DopriTolerance& tolerance() const { return stepper_.tolerance(); }

 private:
  Dopri5 stepper_;
  Vec x_cur_{}, k_cur_{}, x_old_{}, k_old_{};
  double t_cur_ = 0.0, t_old_ = 0.0, dt_ = 0.0;
  bool deriv_ready_ = false;
};

// y from t0 to t1 by accepted steps (the last one cut to end at t1), starting with the step dt.
template <class Rhs>
void integrate_controlled(const DopriTolerance& tol, const Rhs& f, Vec& y, double t0, double t1,
                          double dt) {
  Dopri5 stepper(tol);
  Vec k{}, y_new, k_new;
  bool deriv_ready = false;  // the first derivative only once a step is due
  double t = t0;
  while (t1 - t > std::numeric_limits<double>::epsilon()) {
    if (!deriv_ready) {
      f(y, k, t);
      deriv_ready = true;
    }
    if ((t + dt) - t1 > std::numeric_limits<double>::epsilon()) dt = t1 - t;
    int attempts = 0;
    bool accepted = false;
    do {
      accepted = stepper.try_step(f, y, k, t, y_new, k_new, dt);
      if (attempts++ >= kMaxRejectedSteps) {
        throw std::runtime_error(
            "full model: the contact-phase step size control failed (no acceptable step)");
      }
    } while (!accepted);
    y = y_new;
    k = k_new;
  }
}

}  // namespace whirlbench::full_model_detail
