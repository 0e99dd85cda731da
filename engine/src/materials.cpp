#include "engine/materials.hpp"

namespace adit {

const std::vector<MaterialDef>& materials() {
  static const std::vector<MaterialDef> kMaterials = {
      {"shotcrete", {0.55f, 0.54f, 0.52f}, MaterialClass::Matte, false},
      {"concrete", {0.65f, 0.65f, 0.63f}, MaterialClass::Matte, true},
      {"rock", {0.45f, 0.40f, 0.34f}, MaterialClass::Matte, false},
      {"steel", {0.70f, 0.72f, 0.75f}, MaterialClass::Reflective, false},
      {"foil", {0.85f, 0.85f, 0.80f}, MaterialClass::Reflective, true},
      {"membrane", {0.08f, 0.08f, 0.09f}, MaterialClass::Absorbing, true},
      {"wood", {0.60f, 0.45f, 0.28f}, MaterialClass::Matte, false},
      {"hivis", {1.00f, 0.55f, 0.05f}, MaterialClass::Matte, false},
      {"yellow_paint", {0.95f, 0.75f, 0.05f}, MaterialClass::Matte, false},
      {"carbon", {0.15f, 0.15f, 0.17f}, MaterialClass::Matte, false},
  };
  return kMaterials;
}

int materialIndex(const std::string& name) {
  const auto& m = materials();
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> materialNames() {
  std::vector<std::string> n;
  for (const auto& m : materials()) n.push_back(m.name);
  return n;
}

const char* semanticName(SemanticClass c) {
  static const char* kNames[] = {"none", "wall", "floor", "ceiling", "prop", "person", "forklift", "fan", "drone"};
  const auto i = static_cast<std::size_t>(c);
  return i < sizeof kNames / sizeof kNames[0] ? kNames[i] : "?";
}

Eigen::Vector3f semanticColour(SemanticClass c) {
  switch (c) {
    case SemanticClass::None: return {0, 0, 0};
    case SemanticClass::Wall: return {0.50f, 0.50f, 0.85f};
    case SemanticClass::Floor: return {0.45f, 0.30f, 0.15f};
    case SemanticClass::Ceiling: return {0.30f, 0.70f, 0.80f};
    case SemanticClass::Prop: return {0.60f, 0.20f, 0.80f};
    case SemanticClass::Person: return {1.00f, 0.15f, 0.15f};
    case SemanticClass::Forklift: return {1.00f, 0.85f, 0.00f};
    case SemanticClass::Fan: return {0.10f, 0.90f, 0.30f};
    case SemanticClass::Drone: return {1.00f, 1.00f, 1.00f};
    default: return {0, 0, 0};
  }
}

}  // namespace adit
