#pragma once
// Surface materials: a colour for cameras and a class for the depth sensor (L515: no return
// or garbage on reflective and laser-absorbing surfaces).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace adit {

enum class MaterialClass : std::uint8_t { Matte, Reflective, Absorbing };

struct MaterialDef {
  std::string name;
  Eigen::Vector3f rgb;  // 0..1
  MaterialClass cls = MaterialClass::Matte;
  bool featureless = false;  // too little texture for visual odometry
};

// The built-in materials; index = material id in label images.
const std::vector<MaterialDef>& materials();
// Index of a material by name, or -1.
int materialIndex(const std::string& name);
std::vector<std::string> materialNames();

// Semantic classes of the segmentation image, each with a fixed id and colour.
enum class SemanticClass : std::uint8_t { None = 0, Wall, Floor, Ceiling, Prop, Person, Forklift, Fan, Drone, Count };
const char* semanticName(SemanticClass c);
Eigen::Vector3f semanticColour(SemanticClass c);

}  // namespace adit
