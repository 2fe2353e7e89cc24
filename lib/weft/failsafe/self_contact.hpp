#pragma once
// Cloth-cloth contact for one step (Bridson, Fedkiw, Anderson 2002): proximity repulsions, then collision impulses
// and rigid impact zones as the failsafe until no pair collides during the step; and the end-of-frame
// intersection audit.
#include <string>
#include <vector>

#include "weft/failsafe/intersection_audit.hpp"
#include "weft/model/cloth_system.hpp"
#include "weft/proximity/pair_cache.hpp"
#include "weft/response/contact_rounds.hpp"

namespace weft::failsafe {

class SelfContact {
 public:
  /// All cloths of `system` together (cloth-cloth contact counts as self-contact). The repulsion thickness is the
  /// largest cloth thickness, its spring the largest stretch stiffness, its friction the mean of the cloths'.
  explicit SelfContact(const model::ClothSystem& system);

  /// Cloth-cloth contact of the step on the mid-step velocities v (m/s) from positions x (m), after obstacle contact
  /// and strain limiting (`contact`, which this alternates with): repulsions, then collisions until none is left.
  /// The failure's reason, empty when resolved. `is_strain_within`: every edge was within the strain limit at v
  /// (response::Responded).
  std::string respond(const Vec3s& x, double t1, double dt, bool is_strain_within, response::ContactRounds& contact,
                      Vec3s& v);

  /// Proximity repulsions (Bridson et al. 2002, Sec. 7.2) on the mid-step velocities v for the pairs closer than
  /// the thickness at x. Vertices with a nonzero `held` normal (in contact with an obstacle this step, #V or
  /// empty) may be repelled out of the obstacle but not into it.
  void repel(const Vec3s& x, double dt, const Vec3s& held, Vec3s& v);

  /// Changes v so that x + dt v has no cloth-cloth collision during the step: impulses per pair, then rigid impact
  /// zones. False, with a reason, when the zones reach their cap (the step is then rejected and dt halved). Held
  /// vertices as for repel(), and of overwhelming mass in a zone, so cloth-cloth contact does not push them back
  /// into the obstacle. A vertex pushed by a collision impulse gets that direction in `pressed` (#V) unless it
  /// has one. With `dirty` (#V), only pairs with a dirty vertex are tested: the caller knows the others free of
  /// collisions (an earlier call, after which only the dirty vertices changed velocity).
  bool resolve(const Vec3s& x, double dt, const Vec3s& held, Vec3s& v, Vec3s& pressed, std::string& why,
               const std::vector<char>* dirty = nullptr);

  /// Intersecting triangle pairs at x (the exact audit), for the frame's quality check.
  int intersections(const Vec3s& x) const;
  /// The pair list and its rooms, for a checkpoint (PairCache::state), and back.
  proximity::PairList pair_list() const { return cache_.state(); }
  void restore_pair_list(const proximity::PairList& pairs) { cache_.restore(pairs); }

  /// Cloth-cloth collisions, strain limiting and obstacle contact alternate at most this often in respond(). A
  /// pinch's excess strain about halves per round: with 6 rounds and obstacle contact only after them, 29 of the
  /// drape's steps were rejected; now 1.
  static constexpr int kRounds = 10;
  /// Rounds of detection and merging before a step is given up (Bridson et al. iterate until none is left).
  static constexpr int kZoneRounds = 20;
  /// Rounds of one impulse per colliding pair before the zones take over (Bridson et al. use a few).
  static constexpr int kImpulseRounds = 3;
  /// How far a vertex may move, in shortest edges and relative to the cloth's mean motion, before the candidate
  /// pairs are searched again (pair_cache.hpp). Larger rooms take in neighbours on the same sheet, whose pairs every
  /// select then looks at: 0.35 cost the drape a third more than 0.25, and 0.2 was the fastest of 0.175-0.25.
  static constexpr double kMarginEdges = 0.2;

 private:
  const model::ClothSystem& system_;
  proximity::PairCache cache_;       ///< the hierarchy, built once over the rest shape, and its candidate pairs
  mutable IntersectionAudit audit_;  ///< its own hierarchy, over the rest shape too, refit per audit
  std::vector<double> mass_;         ///< 0 for pinned vertices
  double thickness_ = 0.0, stiffness_ = 0.0, friction_ = 0.0;
};

}  // namespace weft::failsafe
