#pragma once
// Plain scene data, as loaded and resolved from a JSON scene file (scenes/README.md documents every key).
// Everything here is SI and in world coordinates; the loader has applied transforms and presets.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "weft/character/skinned_mesh.hpp"
#include "weft/core/transform.hpp"
#include "weft/core/types.hpp"

namespace weft::scene {

/// Frame numbers lie in [-kMaxFrameNumber, kMaxFrameNumber]: film frames stay far below, and every sum or
/// difference of two frame numbers, plus one, still fits an int.
inline constexpr int kMaxFrameNumber = 10'000'000;
/// Most frames after `start` in a scene: about 11.6 hours at 24 fps; bounds every per-frame list and loop.
inline constexpr int kMaxFrameCount = 1'000'000;
/// fps lies in [kMinFps, kMaxFps]: a frame lasts from 10 us (100 default dt_min) to 1000 s.
inline constexpr double kMinFps = 1e-3;
inline constexpr double kMaxFps = 1e5;
/// Most substeps a frame may need at the largest step the solver takes; more would hold a farm slot for ever.
inline constexpr double kMaxSubstepsPerFrame = 1e6;

/// Frame range: frame f is at time (f - start) / fps seconds; frame `start` is the initial state.
struct Frames {
  int start = 1;
  int end = 48;
  double fps = 24.0;  ///< frames per second, > 0
  double time_of(int frame) const { return (frame - start) / fps; }
};

/// One keyframe of a rigid motion: an offset from the initial placement at `time` seconds.
/// `translate` is added (m); `rotate` (Euler degrees, x then y then z) turns about the object's pivot.
struct MotionKey {
  double time = 0.0;
  Vec3 translate = Vec3::Zero();
  Vec3 rotate = Vec3::Zero();
};

/// Keyframed rigid motion, keys sorted by time; linear translation, slerp rotation; holds outside the keys.
struct Motion {
  std::vector<MotionKey> keys;  ///< empty: static
  bool is_static() const { return keys.empty(); }
};

/// The time-integration rule of a step.
enum class Integrator {
  kBridson2003,    ///< explicit elastic half steps around implicit damping (Bridson, Marino, Fedkiw 2003, Sec. 4)
  kBackwardEuler,  ///< linearised backward Euler, one Newton step (Baraff and Witkin 1998): membrane implicit
};

struct Solver {
  Integrator integrator = Integrator::kBridson2003;
  double dt_max = 1.0 / 240.0;       ///< s, upper bound of the adaptive step
  double dt_min = 1e-7;              ///< s, below this the run fails (exit 1)
  double strain_limit = 0.1;         ///< max relative edge stretch or compression per step (Bridson 2002)
  bool self_collision = true;        ///< cloth-cloth contact: repulsions, impact zones, end-of-frame audit
  double cfl = 0.9;                  ///< safety factor on the elastic stability estimate, in (0, 1]
  double max_step_displacement = 0;  ///< m per step near obstacles; 0 means half the shortest rest edge
  double cg_tolerance = 1e-5;        ///< relative residual of the implicit damping solve
  int cg_max_iterations = 200;
  int strain_iterations = 100;  ///< Gauss-Seidel sweeps of strain limiting per step
};

/// Cloth material, SI. Presets fill these from ../shared/materials/measured-fabrics.csv.
struct Material {
  std::string preset;              ///< name of the preset used, empty if none
  double density = 0.0;            ///< kg/m^2 (areal)
  double stretch_stiffness = 0.0;  ///< N/m, membrane stiffness E * thickness along warp and weft
  double shear_stiffness = 0.0;    ///< N/m, in-plane shear stiffness
  double bending_stiffness = 0.0;  ///< N*m, bending rigidity B
  double damping = 0.0;    ///< s, Kelvin-Voigt time constant (viscous stress = damping * stiffness * strain rate)
  double friction = 0.0;   ///< Coulomb coefficient for contact with this cloth
  double thickness = 0.0;  ///< m, contact offset from obstacles
};

/// What a pin or a sticky zone holds its vertices to: the world, or an obstacle that carries them as it moves
/// and deforms.
struct Target {
  std::string obstacle;     ///< the obstacle's name; empty: the world
  int obstacle_index = -1;  ///< into Scene::obstacles; -1: the world (resolved once all obstacles are read)
  std::string pointer;      ///< JSON pointer of the "target" key, for messages
};

/// A set of cloth vertices held in place: moved by keyframes, or carried by an obstacle.
struct Pin {
  std::string pointer;        ///< JSON pointer of this pin, for messages (e.g. /cloths/0/pins/1)
  std::vector<int> vertices;  ///< sorted, unique, non-empty
  Motion motion;              ///< offsets about the rest centroid of `vertices` (world target only)
  Target target;              ///< an obstacle: each vertex rides on its closest surface point at time 0
};

/// Cloth points pulled to a target by zero-length springs that break when pulled too far (Bridson, Marino,
/// Fedkiw 2003, Sec. 7, "sticky" regions). Active on frames [first_frame, last_frame], fading in and out.
struct StickyZone {
  std::string name;
  std::string pointer;        ///< e.g. /sticky_zones/0
  int cloth = 0;              ///< index into Scene::cloths
  std::vector<int> vertices;  ///< the cloth's vertex indices, sorted, unique, non-empty, none pinned
  Target target;              ///< world: each point's position at activation; obstacle: its surface point then
  int first_frame = 0, last_frame = 0;  ///< the window, frames of Scene::frames (first < last)
  int fade_frames = 0;                  ///< frames over which the pull ramps up after first and down before last
  double stiffness = 0.0;               ///< N/m: the whole zone's pull per metre, shared by the points by area
  double damping = 0.0;                 ///< N s/m: the whole zone's, shared the same way
  double break_distance = 0.0;          ///< m: a point farther than this from its target lets go; 0: never
};

/// A cloth: resolved triangle mesh in world space at frame start.
struct Cloth {
  std::string name;
  std::string pointer;                  ///< e.g. /cloths/0
  std::string source;                   ///< "grid 64x64" or the mesh file path, for the plan and messages
  Vec3s positions;                      ///< #V x 3, metres, world space, rest and initial state
  Tris triangles;                       ///< #F x 3, counter-clockwise seen from the side the normal points to
  Vec3 warp_direction = Vec3::UnitX();  ///< world direction of the material's warp axis (local +x)
  Material material;
  std::vector<Pin> pins;
  /// Texture coordinates as (vertex, uv) pairs (TriangleMesh::uvs); empty when the mesh has none.
  std::vector<std::pair<int, Vec2>> uvs;
};

struct Shape {
  enum class Kind { kPlane, kSphere, kBox, kCylinder, kMesh };
  Kind kind = Kind::kPlane;
  double radius = 0.0;       ///< m, sphere and cylinder
  double height = 0.0;       ///< m, cylinder: full length along local y, centred at the origin
  Vec3 size = Vec3::Zero();  ///< m, box edge lengths (full size, centred at the origin)
  std::string file;          ///< mesh: the file or the sequence pattern as written in the scene
  Vec3s vertices;            ///< mesh: #V x 3, m, local coordinates (scale applied); deforming: at time 0
  Tris triangles;            ///< mesh
  double scale = 1.0;        ///< mesh: the transform's scale, already applied to `vertices` and `sequence`
  /// mesh with skinned animation (the file's bones and the chosen animation); null for a static mesh
  std::shared_ptr<const character::SkinnedMesh> skin;
  /// mesh sequence: local positions (scale applied) at frames start, start + 1, ..., end
  std::vector<Vec3s> sequence;
  /// mesh with "cap_holes": the boundary loops closed by fans (scene/mesh_topology.hpp); their cap vertices come
  /// last in `vertices` and `sequence`, and follow the loops' means when the mesh deforms
  std::vector<std::vector<int>> cap_loops;
  double voxel_size = 0.0;  ///< mesh: m, SDF voxel edge; 0: derived (obstacle/build.cpp)
  double half_width = 0.0;  ///< mesh: SDF band half-width, voxels; 0: derived
  bool is_deforming() const { return skin != nullptr || !sequence.empty(); }
};

/// A rigid obstacle: `shape` in local coordinates, placed by `placement` (scale applied to the shape
/// dimensions), then moved by `motion` about the placement's translation.
struct Obstacle {
  std::string name;
  std::string pointer;
  Shape shape;
  Pose placement;
  Motion motion;
  std::optional<double> friction;  ///< Coulomb coefficient; unset: the touching cloth's material friction
  std::optional<double> tau;       ///< m, forecasting band; unset: twice the touching cloth's thickness
  bool is_forecasting = true;      ///< false: plain projection onto the thickness (for comparison)
};

/// One key of the wind velocity: the air's velocity at `time` seconds after frame `start`.
struct WindKey {
  double time = 0.0;             ///< s, >= 0
  Vec3 velocity = Vec3::Zero();  ///< m/s, world space
};

/// Smooth deterministic gusts added to the keyed wind: per axis, seeded value noise in [-1, 1] (one random value
/// every `time_scale` seconds, blended by a quintic smoothstep) times `amplitude`. A pure function of time.
struct Gusts {
  Vec3 amplitude = Vec3::Zero();  ///< m/s per axis, >= 0; zero: no gusts
  double time_scale = 1.0;        ///< s between independent values, in [0.001, 1e6]
  std::uint64_t seed = 0;         ///< picks the noise
  bool is_on() const { return amplitude.maxCoeff() > 0.0; }
};

/// The air around the cloths: quadratic drag and lift on every triangle against the wind (model/aerodynamics.hpp).
struct Air {
  double density = 1.2;       ///< kg/m^3 (sea level, 20 C); 0: no air forces
  double drag = 1.0;          ///< normal (pressure) drag coefficient C_d, flat plate face-on
  double lift = 0.5;          ///< lift coefficient C_l of the term proportional to sin(a) cos(a) at attack angle a
  double friction = 0.01;     ///< tangential skin-friction coefficient C_f (both faces)
  std::vector<WindKey> wind;  ///< sorted by strictly increasing time, linear between keys; empty: still air
  Gusts gusts;
  bool is_on() const { return density > 0.0 && (drag > 0.0 || lift > 0.0 || friction > 0.0); }
};

struct Output {
  std::string dir;   ///< relative to the current directory
  bool hdf5 = true;  ///< <dir>/cache.h5
  bool obj = false;  ///< <dir>/obj/<cloth>.<frame>.obj
};

struct Scene {
  std::string path;                 ///< the scene file as given
  std::string text;                 ///< its JSON text
  std::vector<std::string> assets;  ///< every file it reads (resolved paths), in reading order
  Frames frames;
  Vec3 gravity = Vec3(0.0, -9.81, 0.0);  ///< m/s^2
  Solver solver;
  std::vector<Cloth> cloths;
  std::vector<Obstacle> obstacles;
  std::vector<StickyZone> sticky_zones;
  Air air;
  Output output;
  /// Located warnings for the user ("path:line:column: pointer: warning: ..."), e.g. an open obstacle mesh.
  std::vector<std::string> warnings;
};

}  // namespace weft::scene
