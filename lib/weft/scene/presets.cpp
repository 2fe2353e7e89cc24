#include "weft/scene/presets.hpp"

#include <algorithm>

namespace weft::scene {

namespace {

// One measured row of ../shared/materials/measured-fabrics.csv, SI, values copied as published there.
struct PenavaRow {   // Penava, Simic Penava, Knezic 2014, plain-woven fabrics, tensile tests
  double density;    // kg/m^2
  double thickness;  // m
  double poisson;    // Poisson's ratio
  double stretch;    // N/m, E * thickness (the CSV's stretch_N_per_m)
};
struct MatsudairaRow {  // Matsudaira et al. 2015, J. Textile Eng. 61(6):69-73, KES-F
  double density;       // kg/m^2, KES W
  double thickness;     // m, KES T
  double bending;       // N*m, KES B
};

// CSV rows "Penava et al. 2014, <fabric>".
constexpr PenavaRow kPenavaCotton{0.1503, 0.000318, 0.243, 261.1};     // cotton 100%
constexpr PenavaRow kPenavaWool{0.2348, 0.000568, 0.277, 96.6};        // wool 100%
constexpr PenavaRow kPenavaWoolLycra{0.1782, 0.000328, 0.071, 24.9};   // wool 95% lycra 5%
constexpr PenavaRow kPenavaPolyester{0.1646, 0.000252, 0.381, 120.5};  // polyester 100%
// CSV rows "Matsudaira et al. 2015, <fabric>".
constexpr MatsudairaRow kMatsudairaCottonBroadcloth{0.1238, 0.000497, 1.157e-5};  // A cotton broadcloth
constexpr MatsudairaRow kMatsudairaWoolTropical{0.1629, 0.000407, 6.57e-6};       // B wool tropical
constexpr MatsudairaRow kMatsudairaPolyesterTropical{0.1165, 0.000340, 7.55e-6};  // C polyester tropical
constexpr MatsudairaRow kMatsudairaPolyesterFaille{0.1043, 0.000226, 1.863e-6};   // F polyester faille

// Assumption: the in-plane shear modulus of an isotropic sheet, G = E / (2 (1 + nu)); woven fabrics are not
// isotropic (their shear stiffness is usually far lower), but the CSV has no shear measurement.
double isotropic_shear(const PenavaRow& row) { return row.stretch / (2.0 * (1.0 + row.poisson)); }

Material make(const std::string& name, double density, double thickness, const PenavaRow& in_plane, double bending) {
  Material m;
  m.preset = name;
  m.density = density;
  m.thickness = thickness;
  m.stretch_stiffness = in_plane.stretch;
  m.shear_stiffness = isotropic_shear(in_plane);
  m.bending_stiffness = bending;
  m.damping = kDefaultDamping;
  m.friction = kDefaultFriction;
  return m;
}

// Fibre presets: density, thickness and stretch from the Penava row, bending from the Matsudaira fabric of the
// same fibre (Penava measured no bending).
Material penava_preset(const std::string& name, const PenavaRow& row, const MatsudairaRow& bending_from) {
  return make(name, row.density, row.thickness, row, bending_from.bending);
}

// Named fabrics: density, thickness and bending from the Matsudaira row; stretch and shear from the Penava row
// of the same fibre (assumption: Matsudaira measured no tensile properties).
Material matsudaira_preset(const std::string& name, const MatsudairaRow& row, const PenavaRow& in_plane_from) {
  return make(name, row.density, row.thickness, in_plane_from, row.bending);
}

std::vector<Material> all_presets() {
  return {
      penava_preset("cotton", kPenavaCotton, kMatsudairaCottonBroadcloth),
      penava_preset("wool", kPenavaWool, kMatsudairaWoolTropical),
      penava_preset("polyester", kPenavaPolyester, kMatsudairaPolyesterTropical),
      // No wool/lycra row in Matsudaira 2015: bending of the nearest fabric, B wool tropical.
      penava_preset("wool_lycra", kPenavaWoolLycra, kMatsudairaWoolTropical),
      matsudaira_preset("cotton_broadcloth", kMatsudairaCottonBroadcloth, kPenavaCotton),
      matsudaira_preset("wool_tropical", kMatsudairaWoolTropical, kPenavaWool),
      matsudaira_preset("polyester_tropical", kMatsudairaPolyesterTropical, kPenavaPolyester),
      matsudaira_preset("polyester_faille", kMatsudairaPolyesterFaille, kPenavaPolyester),
  };
}

const std::vector<Material>& presets() {
  static const std::vector<Material> table = all_presets();
  return table;
}

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Material& m : presets()) out.push_back(m.preset);
    return out;
  }();
  return names;
}

std::optional<Material> find_preset(const std::string& name) {
  const auto& table = presets();
  const auto it = std::find_if(table.begin(), table.end(), [&](const Material& m) { return m.preset == name; });
  if (it == table.end()) return std::nullopt;
  return *it;
}

}  // namespace weft::scene
