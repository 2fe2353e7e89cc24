#pragma once
// Cloth-obstacle response of one step (Bridson, Marino, Fedkiw 2003, Sec. 6 and step 2 of Sec. 4): obstacle contact
// with interface forecasting, alternated with strain limiting, and the memory the step's passes share.
#include <string>
#include <vector>

#include "weft/model/cloth_system.hpp"
#include "weft/obstacle/obstacle.hpp"
#include "weft/response/obstacle_contact.hpp"
#include "weft/response/strain_limit.hpp"
#include "weft/scene/scene.hpp"

namespace weft::response {

/// What obstacle contact and strain limiting left: the vertices still inside, and whether every edge ends within the
/// strain limit (known only when the last sweep corrected nothing).
struct Responded {
  int unresolved = 0;
  bool is_strain_within = false;
};

class ContactRounds {
 public:
  /// The contact settings of the scene's obstacles over `system` and `obstacles` (built from the same scene, and
  /// outliving this). InputError when a band is not wider than a cloth (scene::check_contact_bands).
  ContactRounds(const scene::Scene& scene, const model::ClothSystem& system, const obstacle::Obstacles& obstacles);

  /// Obstacle contact at positions x (m) for the step ending at t1 (s), alternated with strain limiting on the
  /// mid-step velocities v (m/s) until strain limiting corrects nothing. With `is_strict` false (no dt resolved the
  /// step: a pinch), strain limiting gets the last word, unblocked by contact, and what is left inside is counted.
  /// Starts the step's contact memory.
  Responded respond_and_limit(const Vec3s& x, double t1, double dt, bool is_strict, Vec3s& v);
  /// One obstacle contact pass over the vertices `only` flags (all when empty), within the step's memory.
  ContactReport respond(const Vec3s& x, double t1, double dt, const std::vector<char>& only, Vec3s& v);
  /// Strain limiting (strain_limit.hpp) at the scene's limit and sweeps, its push added to the step's.
  StrainReport limit_strain(const Vec3s& x, double dt, const Vec3s& contact_normal, std::vector<char>& touched,
                            Vec3s& v, const std::vector<char>* moved = nullptr);

  bool has_obstacles() const { return !obstacles_.empty(); }
  /// Per vertex, the outward normal of its latest obstacle contact in this step (zero or empty when none).
  const Vec3s& normal() const { return memory_.normal; }
  /// Per vertex, the position-only part of this step's velocity changes (m/s), removed after the position update.
  const Vec3s& push() const { return memory_.push; }
  /// The largest contact band of any obstacle and cloth, m.
  double widest_band() const { return widest_band_; }

  /// Contact and strain limiting alternate at most this often per step; 4 settles a drape over a sphere.
  static constexpr int kRounds = 4;

 private:
  const model::ClothSystem& system_;
  const obstacle::Obstacles& obstacles_;
  std::vector<ContactSettings> settings_;  ///< per obstacle
  double strain_limit_ = 0.0;
  int strain_iterations_ = 0;
  double widest_band_ = 0.0;
  ContactMemory memory_;  // per step, kept to avoid reallocation
};

}  // namespace weft::response
