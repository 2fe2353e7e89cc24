#pragma once
// The stages' own state that a checkpoint keeps beside positions and velocities, and its bytes (cache/checkpoint.hpp
// stores them without knowing their types).
#include <string>
#include <vector>

#include "weft/proximity/pair_cache.hpp"
#include "weft/response/sticky_zones.hpp"

namespace weft::sim {

struct StageState {
  std::vector<response::Attachments> zones;  ///< per sticky zone
  proximity::PairList pairs;                 ///< the cloth-cloth pair list (empty without self-collision)
};

/// The sticky zones (response::write_attachments), then the pair list (proximity::write_pair_list).
std::string write_stage_state(const StageState& state);
/// Reads what write_stage_state wrote; IoError naming `what` when the bytes do not parse.
StageState read_stage_state(const std::string& bytes, const std::string& what);

}  // namespace weft::sim
