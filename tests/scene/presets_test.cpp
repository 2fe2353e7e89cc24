// The presets hard-code numbers from ../shared/materials/measured-fabrics.csv; this checks the copy, row by row,
// against the mapping that scenes/README.md documents.
#include "weft/scene/presets.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "test_util.hpp"

namespace weft::scene {
namespace {

constexpr const char* kCsvPath = WEFT_SOURCE_DIR "/../shared/materials/measured-fabrics.csv";
// The values are copied digit for digit; only decimal-to-binary rounding and the shear formula's two
// operations separate them, so 1e-9 relative is far above round-off and far below any real edit.
constexpr double kRel = 1e-9;

using Row = std::map<std::string, std::string>;  // column name -> field

// Rows by fabric name; '#' lines are comments, the first other line is the header.
std::map<std::string, Row> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, Row> rows;
  std::vector<std::string> header;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string field;
    while (std::getline(s, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    if (header.empty()) {
      header = fields;
      continue;
    }
    Row row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows[row["fabric"]] = row;
  }
  return rows;
}

double number(const std::map<std::string, Row>& rows, const std::string& fabric, const std::string& column) {
  const auto row = rows.find(fabric);
  if (row == rows.end()) ADD_FAILURE() << "no CSV row '" << fabric << "'";
  if (row == rows.end() || row->second.count(column) == 0 || row->second.at(column).empty()) {
    ADD_FAILURE() << "no value for '" << fabric << "', column " << column;
    return std::nan("");
  }
  return std::stod(row->second.at(column));
}

struct Mapping {
  std::string preset;
  std::string density_row;  // density and thickness come from this row
  std::string stretch_row;  // a Penava row: stretch_N_per_m and poisson_ratio
  std::string bending_row;  // a Matsudaira row: bending_N_m
};

// The sources stated in scenes/README.md.
const std::vector<Mapping> kMappings = {
    {"cotton", "cotton 100%", "cotton 100%", "A cotton broadcloth"},
    {"wool", "wool 100%", "wool 100%", "B wool tropical"},
    {"polyester", "polyester 100%", "polyester 100%", "C polyester tropical"},
    {"wool_lycra", "wool 95% lycra 5%", "wool 95% lycra 5%", "B wool tropical"},
    {"cotton_broadcloth", "A cotton broadcloth", "cotton 100%", "A cotton broadcloth"},
    {"wool_tropical", "B wool tropical", "wool 100%", "B wool tropical"},
    {"polyester_tropical", "C polyester tropical", "polyester 100%", "C polyester tropical"},
    {"polyester_faille", "F polyester faille", "polyester 100%", "F polyester faille"},
};

TEST(Presets, NamesAreTheDocumentedOnes) {
  std::vector<std::string> names;
  for (const Mapping& m : kMappings) names.push_back(m.preset);
  EXPECT_EQ(preset_names(), names);
  EXPECT_EQ(find_preset("silk"), std::nullopt);
}

TEST(Presets, ValuesMatchTheirCsvRows) {
  if (!std::filesystem::exists(kCsvPath)) GTEST_SKIP() << kCsvPath << " is absent";
  const auto rows = read_csv(kCsvPath);
  ASSERT_EQ(rows.size(), 8u) << "the CSV had 4 Penava and 4 Matsudaira rows when the presets were copied";
  for (const Mapping& map : kMappings) {
    SCOPED_TRACE(map.preset);
    const std::optional<Material> m = find_preset(map.preset);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->preset, map.preset);
    EXPECT_TRUE(test::is_near(m->density, number(rows, map.density_row, "density_kg_per_m2"), 0.0, kRel));
    EXPECT_TRUE(test::is_near(m->thickness, number(rows, map.density_row, "thickness_m"), 0.0, kRel));
    const double stretch = number(rows, map.stretch_row, "stretch_N_per_m");
    EXPECT_TRUE(test::is_near(m->stretch_stiffness, stretch, 0.0, kRel));
    // Isotropic relation G = E / (2 (1 + nu)), applied to the membrane stiffness (an assumption).
    const double poisson = number(rows, map.stretch_row, "poisson_ratio");
    EXPECT_TRUE(test::is_near(m->shear_stiffness, stretch / (2.0 * (1.0 + poisson)), 0.0, kRel));
    EXPECT_TRUE(test::is_near(m->bending_stiffness, number(rows, map.bending_row, "bending_N_m"), 0.0, kRel));
    EXPECT_EQ(m->damping, kDefaultDamping);
    EXPECT_EQ(m->friction, kDefaultFriction);
  }
}

TEST(Presets, DefaultsAreTheDocumentedNumbers) {
  EXPECT_EQ(kDefaultDamping, 1e-3);
  EXPECT_EQ(kDefaultFriction, 0.3);
}

}  // namespace
}  // namespace weft::scene
