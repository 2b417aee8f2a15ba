#include "whirlbench/engines/engine.hpp"

#include <cmath>

#include "whirlbench/core/errors.hpp"

namespace whirlbench::engines {

std::string to_string(ContactMapping m) {
  switch (m) {
    case ContactMapping::textbook:
      return "textbook";
    case ContactMapping::matched:
      return "matched";
  }
  return "unknown";
}

std::string to_string(BoreKind b) {
  switch (b) {
    case BoreKind::exact:
      return "exact";
    case BoreKind::faceted:
      return "faceted";
  }
  return "unknown";
}

ContactMapping parse_contact_mapping(const std::string& s) {
  if (s == "textbook") return ContactMapping::textbook;
  if (s == "matched") return ContactMapping::matched;
  throw InvalidParameter("mapping", s, "textbook | matched");
}

BoreKind parse_bore_kind(const std::string& s) {
  if (s == "exact") return BoreKind::exact;
  if (s == "faceted") return BoreKind::faceted;
  throw InvalidParameter("bore", s, "exact | faceted");
}

double EngineSettings::resolved_time_step(const Scene& scene) const {
  if (time_step == 0.0) return scene.contact_time_scale() / 50.0;
  if (!std::isfinite(time_step) || time_step < 0.0) {
    throw InvalidParameter("time_step", time_step, "(0, inf) s, or 0 for T/50");
  }
  return time_step;
}

}  // namespace whirlbench::engines
