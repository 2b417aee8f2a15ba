#include "whirlbench/engines/engine.hpp"

#include <cmath>
#include <stdexcept>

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

std::string to_string(ContactLaw law) {
  switch (law) {
    case ContactLaw::compliant:
      return "compliant";
    case ContactLaw::rigid:
      return "rigid";
  }
  return "unknown";
}

const VariantInfo& EngineInfo::variant(const std::string& variant_name) const {
  if (variants.empty()) throw std::logic_error("engine '" + name + "' declares no variant");
  if (variant_name.empty()) return variants.front();
  for (const VariantInfo& v : variants) {
    if (!v.name.empty() && v.name == variant_name) return v;
  }
  std::string accepted;
  for (const std::string& n : variant_names()) accepted += (accepted.empty() ? "" : " | ") + n;
  throw InvalidParameter("variant", variant_name,
                         accepted.empty() ? name + " has no variants" : accepted);
}

std::vector<std::string> EngineInfo::variant_names() const {
  std::vector<std::string> names;
  for (const VariantInfo& v : variants) {
    if (!v.name.empty()) names.push_back(v.name);
  }
  return names;
}

Recipe Engine::recipe(const RecipeRequest&) const {
  throw UnsupportedFeature(info().name + " provides no contact recipe");
}

double EngineSettings::resolved_time_step(const Scene& scene) const {
  if (time_step == 0.0) return scene.contact_time_scale() / 50.0;
  if (!std::isfinite(time_step) || time_step < 0.0) {
    throw InvalidParameter("time_step", time_step, "(0, inf) s, or 0 for T/50");
  }
  return time_step;
}

}  // namespace whirlbench::engines
