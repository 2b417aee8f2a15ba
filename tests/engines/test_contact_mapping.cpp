// Purpose: check the textbook and discretisation-matched contact mappings (ENGINE-NOTES) against
// an independent simulation of the row an engine solves, J v1 + CFM F = (ERP / h) delta0 with
// F >= 0 (a backward-Euler Kelvin-Voigt step, released when the force would be negative): the
// matched mapping's one-step map has the continuous oscillator's exact eigenvalues and restores
// X(eta) (eq 7); the textbook mapping's restitution falls short by O(h / T).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/contact_mapping.hpp"

namespace {

using whirlbench::InvalidParameter;
using whirlbench::kPi;
using whirlbench::restitution_coefficient;
using namespace whirlbench::engines;

constexpr double kMass = 1.0;                           // kg
constexpr double kStiffness = 1.0e6;                    // N/m (the default SI scene at kappa = 1e4)
const double kT = kPi * std::sqrt(kMass / kStiffness);  // contact time scale T (s)

// One step of the engine's contact row for a body of mass M against a fixed wall, written from
// the row itself: delta = penetration (m), rate = d delta / dt (m/s), separation speed
// J v1 = -rate1, and v1 = v0 + h F / M along the normal. The row is active when the body
// penetrates at the start of the step (collision detection at the start, no speculative contact).
struct WallState {
  double delta = 0.0, rate = 0.0;
};
WallState engine_row_step(const WallState& s, const ErpCfm& ec, double h, bool clamp = true) {
  double F = 0.0;
  if (s.delta > 0.0 || !clamp) {
    // -rate1 + CFM F = ERP delta0 / h,  rate1 = rate0 - h F / M.
    F = (ec.erp * s.delta / h + s.rate) / (h / kMass + ec.cfm);
    if (clamp) F = std::max(F, 0.0);
  }
  WallState out;
  out.rate = s.rate - h * F / kMass;
  out.delta = s.delta + h * out.rate;
  return out;
}

// The unclamped one-step map as a 2x2 matrix (columns: images of (1, 0) and (0, 1)).
std::complex<double> dominant_eigenvalue(const ErpCfm& ec, double h) {
  const WallState a = engine_row_step({1.0, 0.0}, ec, h, false);
  const WallState b = engine_row_step({0.0, 1.0}, ec, h, false);
  const double tr = a.delta + b.rate, det = a.delta * b.rate - b.delta * a.rate;
  const std::complex<double> disc = std::sqrt(std::complex<double>(tr * tr - 4.0 * det));
  return 0.5 * (tr + disc);  // the one with positive imaginary part for an underdamped map
}

// Restitution of one impact at speed V whose crossing of the wall falls at `phase` within a step.
double simulated_restitution(ContactMapping mapping, double eta, double h, double phase) {
  const SpringDamper sd = effective_spring_damper(mapping, kStiffness, eta, kMass, h);
  const ErpCfm ec = erp_cfm(sd, h);
  const double V = 1.0;  // m/s; the map is linear, so restitution does not depend on V
  WallState s{-V * phase * h, V};
  bool touched = false;
  for (int i = 0; i < 100000; ++i) {
    touched = touched || s.delta > 0.0;
    s = engine_row_step(s, ec, h);
    if (touched && s.delta < 0.0) break;  // out of the wall, moving freely
  }
  return -s.rate / V;
}

// Mean over `phases` midpoint onset phases (the sawtooth in the phase averages out exactly on a
// linear stretch with the midpoint rule).
double mean_restitution(ContactMapping mapping, double eta, double h, int phases = 16) {
  double sum = 0.0;
  for (int k = 0; k < phases; ++k)
    sum += simulated_restitution(mapping, eta, h, (k + 0.5) / phases);
  return sum / phases;
}

TEST(ContactMapping, TextbookIsTheWallUnchanged) {
  const double h = kT / 50.0, eta = 0.1;
  const SpringDamper sd =
      effective_spring_damper(ContactMapping::textbook, kStiffness, eta, kMass, h);
  EXPECT_EQ(sd.stiffness, kStiffness);
  EXPECT_DOUBLE_EQ(sd.damping, 2.0 * eta * std::sqrt(kMass * kStiffness));  // eq 3
  const ErpCfm ec = erp_cfm(sd, h);
  EXPECT_DOUBLE_EQ(ec.erp, h * kStiffness / (h * kStiffness + sd.damping));
  EXPECT_DOUBLE_EQ(ec.cfm, 1.0 / (h * kStiffness + sd.damping));
}

TEST(ContactMapping, MatchedOneStepMapHasTheExactEigenvalues) {
  const double w = std::sqrt(kStiffness / kMass);
  for (double eta : {0.01, 0.1, 0.4, 0.9}) {
    for (double h_over_T : {0.5, 0.1, 0.02, 0.005}) {
      SCOPED_TRACE(testing::Message() << "eta = " << eta << ", h/T = " << h_over_T);
      const double h = h_over_T * kT;
      const ErpCfm ec =
          erp_cfm(effective_spring_damper(ContactMapping::matched, kStiffness, eta, kMass, h), h);
      const std::complex<double> lambda = dominant_eigenvalue(ec, h);
      const double wd = w * std::sqrt(1.0 - eta * eta);
      // Exact flow over h: exp((-eta w + i wd) h). Tolerances: rounding of the 2x2 map's entries
      // (condition of the eigenvalues of a near-identity map grows as 1 / (w h)).
      const double tol = 1.0e-13 / (w * h);
      EXPECT_NEAR(std::log(std::abs(lambda)), -eta * w * h, tol);
      EXPECT_NEAR(std::arg(lambda), wd * h, tol);
      // The textbook map: |lambda|^2 = 1 / (1 + 2 eta w h + (w h)^2). Its log-decrement per step
      // exceeds the continuous eta w h by (w h)^2 (1 - 2 eta^2) / 2 at leading order: more damped
      // below eta = 1/sqrt(2), less above (the sign flips; the restitution cases use eta <= 0.4).
      const ErpCfm tb =
          erp_cfm(effective_spring_damper(ContactMapping::textbook, kStiffness, eta, kMass, h), h);
      const std::complex<double> lt = dominant_eigenvalue(tb, h);
      if (eta < std::sqrt(0.5)) {
        EXPECT_LT(std::log(std::abs(lt)), -eta * w * h);
      } else {
        EXPECT_GT(std::log(std::abs(lt)), -eta * w * h);
      }
      EXPECT_NEAR(std::norm(lt), 1.0 / (1.0 + 2.0 * eta * w * h + w * w * h * h), 1e-12);
    }
  }
}

TEST(ContactMapping, MatchedRestitutionIsXOfEta) {
  for (double eta : {0.01, 0.1, 0.4}) {
    const double X = restitution_coefficient(eta);
    for (double h_over_T : {1.0 / 25.0, 1.0 / 50.0, 1.0 / 100.0}) {
      SCOPED_TRACE(testing::Message() << "eta = " << eta << ", h/T = " << h_over_T);
      const double e = mean_restitution(ContactMapping::matched, eta, h_over_T * kT);
      // The one-step map is exact in contact; onset and release fall on the step grid, which
      // scatters single impacts by up to 9 % at eta = 0.4, h = T/25 (a sawtooth in the phase).
      // Its midpoint average over 16 phases leaves O((h/T)^2): measured 2e-4 at eta = 0.4,
      // h = T/50, 9e-4 at h = T/25. 2e-3 covers T/25 with margin (the textbook mapping is 5-17 %
      // short there).
      EXPECT_NEAR(e / X - 1.0, 0.0, 2.0e-3);
    }
  }
}

TEST(ContactMapping, TextbookRestitutionFallsShortAtFirstOrderInH) {
  for (double eta : {0.01, 0.1, 0.4}) {
    const double X = restitution_coefficient(eta);
    std::vector<double> hs = {1.0 / 50.0, 1.0 / 100.0, 1.0 / 200.0, 1.0 / 400.0};
    std::vector<double> err;
    for (double h_over_T : hs) {
      err.push_back(mean_restitution(ContactMapping::textbook, eta, h_over_T * kT) / X - 1.0);
    }
    for (std::size_t i = 0; i < hs.size(); ++i) {
      SCOPED_TRACE(testing::Message() << "eta = " << eta << ", h/T = " << hs[i]);
      EXPECT_LT(err[i], 0.0);  // numerical damping: always short of X(eta)
    }
    // Observed order from the two finest steps: the leading term is O(h); the next one changes
    // the ratio by O(h/T), about 1 % at T/200-T/400, so the order is 1 within 0.05.
    const double order = std::log(err[2] / err[3]) / std::log(hs[2] / hs[3]);
    EXPECT_NEAR(order, 1.0, 0.05) << "eta = " << eta;
  }
  // Leading coefficient as eta -> 0: backward Euler adds (w h)^2 / 2 to the log-decrement of each
  // of the pi / (w h) steps in contact, so X falls short by pi w h / 2 = (pi^2 / 2) h / T.
  // At eta = 0.01, h = T/400 the neglected terms (O(eta), O(h/T)) are measured at 3 %.
  const double h_over_T = 1.0 / 400.0;
  const double err = mean_restitution(ContactMapping::textbook, 0.01, h_over_T * kT) /
                         restitution_coefficient(0.01) -
                     1.0;
  EXPECT_NEAR(-err / h_over_T, kPi * kPi / 2.0, 0.05 * kPi * kPi / 2.0);
}

TEST(ContactMapping, MatchedAtZeroDampingHasALimitButNoErpCfm) {
  const double h = kT / 50.0;
  const double w = std::sqrt(kStiffness / kMass);
  // The limit: K' = 2 M (1 - cos(w h)) / h^2, c' = -h K', continuous in eta at 0.
  const SpringDamper zero =
      effective_spring_damper(ContactMapping::matched, kStiffness, 0.0, kMass, h);
  EXPECT_NEAR(zero.stiffness, 2.0 * kMass * (1.0 - std::cos(w * h)) / (h * h), 1e-9 * kStiffness);
  EXPECT_NEAR(zero.damping, -h * zero.stiffness, 1e-9 * h * kStiffness);
  const SpringDamper tiny =
      effective_spring_damper(ContactMapping::matched, kStiffness, 1e-9, kMass, h);
  EXPECT_NEAR(tiny.stiffness, zero.stiffness, 1e-6 * zero.stiffness);
  // As an explicit spring F = K' delta0 (h K' + c' = 0), the one-step map is a rotation by w h:
  // |lambda| = 1 and arg lambda = w h, the undamped oscillator's exact eigenvalues.
  auto explicit_step = [&](WallState s) {
    const double F = zero.stiffness * s.delta;  // K' (delta0 + h rate1) + c' rate1, h K' + c' = 0
    WallState o;
    o.rate = s.rate - h * F / kMass;
    o.delta = s.delta + h * o.rate;
    return o;
  };
  const WallState a = explicit_step({1.0, 0.0}), b = explicit_step({0.0, 1.0});
  const double tr = a.delta + b.rate, det = a.delta * b.rate - b.delta * a.rate;
  EXPECT_NEAR(det, 1.0, 1e-12);
  EXPECT_NEAR(std::acos(0.5 * tr), w * h, 1e-9);
  // ... but a soft constraint cannot express it: CFM = h / (M (e^2 - 1)) is infinite at eta = 0.
  try {
    erp_cfm(zero, h);
    FAIL() << "erp_cfm accepted the matched mapping at eta = 0";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("eta = 0"), std::string::npos) << e.what();
  }
}

TEST(ContactMapping, RejectsBadInput) {
  const double h = kT / 50.0;
  EXPECT_THROW(effective_spring_damper(ContactMapping::matched, -1.0, 0.1, kMass, h),
               InvalidParameter);
  EXPECT_THROW(effective_spring_damper(ContactMapping::matched, kStiffness, 1.0, kMass, h),
               InvalidParameter);
  EXPECT_THROW(effective_spring_damper(ContactMapping::matched, kStiffness, 0.1, 0.0, h),
               InvalidParameter);
  EXPECT_THROW(effective_spring_damper(ContactMapping::textbook, kStiffness, 0.1, kMass, NAN),
               InvalidParameter);
  EXPECT_THROW(erp_cfm({kStiffness, 0.0}, 0.0), InvalidParameter);
  EXPECT_THROW(parse_contact_mapping("exactish"), InvalidParameter);
  EXPECT_EQ(parse_contact_mapping(to_string(ContactMapping::matched)), ContactMapping::matched);
  EXPECT_EQ(parse_bore_kind(to_string(BoreKind::faceted)), BoreKind::faceted);
  EXPECT_THROW(parse_bore_kind("round"), InvalidParameter);
}

}  // namespace
