// SPDX-License-Identifier: MIT
// A scene: soft bodies, rigid colliders and the simulation settings, as read from a TOML file
// (see data/scenes/*.toml for commented examples). All values are SI units; y is up.
#pragma once

#include "core/data_dir.hpp"  // mesh_dir(): where the built-in scenes' meshes are
#include "core/types.hpp"
#include "neighbors/neighbor_search.hpp"  // BackendChoice
#include "solver/integrators/table.hpp"   // IntegratorChoice, IntegratorSettings
#include "solver/mesh/generators.hpp"     // MeshSource

#include <array>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace softlab::inline solver {

// The seed's variant switches (docs/design.md). Defaults are the consistent forms.
enum class DampingForm { axial, isotropic };                // eq. 2.4 along the spring | eq. 3.51
enum class SphPressureForm { symmetric, seed_difference };  // Müller (L_i+L_j)/2ρ_j | eq. 3.54 as printed
enum class VolumeMode { enclosed, bounding_box };           // divergence theorem | eq. 3.57's B
enum class AreaMode { third, full };                        // area/3 per corner | whole area per corner

struct Weights {         // eq. 3.1
  double alpha = 1.0;    // body control (mass-spring), α > 0
  double beta = 0.0;     // fluidity control (SPH), β ≥ 0
  double gamma = 0.0;    // volume control (internal gas pressure), γ ≥ 0
  double delta = 1.0;    // gravity, δ ≥ 0
  double epsilon = 1.0;  // the body's added force term (BodySpec::added_term), ε ≥ 0
};

struct BodySpec {
  std::string name = "body";
  // copies = [nx, ny, nz] with spacing: a lattice of identical bodies (lattice_copies()).
  std::array<int, 3> copies{1, 1, 1};
  Vec3d spacing = Vec3d::Ones();
  MeshSource mesh;
  Vec3d translate = Vec3d::Zero();
  double scale = 1.0;
  Vec3d velocity = Vec3d::Zero();  // initial velocity of every point
  double mass = 1.0;               // total mass in kg, shared equally by the points
  Weights weights;
  // A force term a program registered (solver/forces/added_term.hpp), weighted by ε; "" for none.
  std::string added_term;
  // Mass-spring (3.49–3.51): stiffness in N/m per spring, damping in N·s/m.
  double ks = 100.0;
  double kd = 0.1;
  DampingForm damping = DampingForm::axial;
  // SPH on the surface points (3.52–3.56).
  double sph_h = 0.1;                  // support radius h_w in m
  double sph_k = 1.0;                  // gas constant k of eq. 3.53
  std::optional<double> sph_strength;  // fluid strength S (solver/forces/fluid_strength.hpp): sets k at load
  std::optional<double> sph_rho0;      // rest density; omitted: each point's initial density
  double sph_mu = 0.0;                 // viscosity μ
  SphPressureForm sph_form = SphPressureForm::symmetric;
  // Internal gas pressure (3.57): P = N / V.
  double pressure_n = 0.0;  // N = nRT in J (N·m)
  VolumeMode volume = VolumeMode::enclosed;
  AreaMode area = AreaMode::third;
  // "Breathing" (seed 5.2, space blobs): every `period` s the gas amount N is re-drawn
  // uniformly from [n_min, n_max] by a generator seeded with `seed` + the body's index.
  struct Breathing {
    double period = 0;  // 0: off
    double n_min = 0, n_max = 0;
    std::uint64_t seed = 1;
  } breathing;
  // The lungs' pressure–volume constraint (seed chapter 6; solver/world/gas_control.hpp).
  struct Lung {
    bool on = false;
    double a = 1.0, b = 1.0, d = 4.0;   // V/V_rest = a + b / (1 + e^{−(P − c)/d})
    double c_inh = 20, c_exh = 10;      // points of maximal compliance
    double pressure_range = 40;         // P runs 0 → 40 → 0 over one cycle
    int frames_per_phase = 200;         // ΔP = pressure_range / frames_per_phase
    double n_inh = 70000, n_exh = 100;  // largest change of N per frame, in seed units
    double n_unit = 1e-3;               // J per seed unit of N
  } lung;
};

// How a mesh collider meets soft points (solver/collision/mesh_collider.hpp): the seed's vertex points,
// or the exact solid of its triangles.
enum class MeshColliderMode { points, triangles };

struct ColliderSpec {
  enum class Kind { plane, sphere, mesh };  // in the order of collider_types()
  Kind kind = Kind::plane;
  std::string name = "collider";
  Vec3d point = Vec3d::Zero();    // plane: a point on it
  Vec3d normal = Vec3d::UnitY();  // plane: the side bodies stay on
  Vec3d center = Vec3d::Zero();   // sphere
  double radius = 1.0;            // sphere
  Vec3d radii = Vec3d::Zero();    // sphere: semi-axes of an ellipsoid (zero: radius on every axis)
  bool inside = false;            // sphere: bodies stay inside it (a rib cage) instead of outside
  // mesh (solver/collision/mesh_collider.hpp): a rigid triangle mesh, placed by scale then translate.
  std::filesystem::path file;
  double scale = 1.0;
  Vec3d translate = Vec3d::Zero();
  MeshColliderMode mode = MeshColliderMode::triangles;
  double threshold = 0.01;   // points: contact distance to a mesh vertex, m
  double depth = 0.05;       // triangles: deepest a point can get into a wall in one step, m
  double restitution = 0.0;  // fraction of the approaching normal speed returned
  double friction = 0.5;     // Coulomb coefficient on the tangential speed
};

struct Scene {
  std::string name = "scene";
  std::string description;
  double dt = 1e-3;                                  // time step in s
  int frames = 1000;                                 // frames to run
  int substeps = 1;                                  // time steps per frame
  IntegratorChoice integrator = "symplectic_euler";  // time integration: an entry of integrators()
  neighbors::BackendChoice backend = "brute";        // neighbour search for SPH: an entry of neighbors::backends()
  Vec3d gravity{0.0, -9.81, 0.0};
  double max_speed = 1e3;   // a point faster than this (m/s) stops the run as a blow-up
  double min_volume = 0.0;  // a body enclosing less than this fraction of its rest volume stops the run (0: off)
  // Contacts between bodies (solver/collision/body_collision.hpp): 0 turns them off.
  double contact_distance = 0;
  double contact_restitution = 0.2;
  neighbors::BackendChoice contact_backend = "dynamic_grid";
  double cg_tolerance = 1e-6;
  int cg_max_iterations = 200;
  CgPreconditioner cg_preconditioner = CgPreconditioner::block_jacobi;
  bool cg_warm_start = true;  // CG starts from the previous step's Δv
  int iterations = 4;         // XPBD and fast mass-spring: solver iterations per step
  std::vector<BodySpec> bodies;
  std::vector<ColliderSpec> colliders;
  std::filesystem::path source;  // the file it came from (empty for a built-in text)

  // The settings its integrator is made with.
  [[nodiscard]] IntegratorSettings integrator_settings() const {
    return {cg_tolerance, cg_max_iterations, cg_preconditioner, cg_warm_start, iterations};
  }
};

// The collider types a scene's `type` names, indexed by ColliderSpec::Kind.
[[nodiscard]] std::span<const Choice> collider_types();

// The bodies a spec with copies = [nx, ny, nz] stands for: x fastest, then y, then z, each
// moved by its lattice offset and named NAME_K; at most `limit` of them. One body without copies.
[[nodiscard]] std::vector<BodySpec> lattice_copies(const BodySpec& spec, std::size_t limit = SIZE_MAX);

// One `key=value` change to a scene, applied to its TOML before validation, so a bad key or
// value is refused with the same message as in a file. Keys:
//   short names   the --set names of the schema (solver/scene/schema.hpp, softlab list --keys)
//   dotted paths  simulation.dt, body.spring.ks, collider.restitution, ... ("body" and
//                 "collider" address every entry; a collider key only the colliders it applies to)
//   case=NAME     the assignments of the scene's [case.NAME] table (e.g. Table 5-1's A–F)
//   preset=NAME   the weights (α, β, γ, δ) of a published model (presets(), seed 3.3)
struct Override {
  std::string key, value;
};
// Parses "key=value"; throws InputError for text without '=' or an empty key.
[[nodiscard]] Override parse_override(std::string_view assignment);

// A published model mapped onto eq. 3.1 (seed section 3.3), with the scene it suits best.
struct Preset {
  std::string_view name, section, model, scene;
  Weights weights;
};
[[nodiscard]] std::span<const Preset> presets();

// Parses and validates a scene. `name` is used in messages ("FILE:LINE: field: problem");
// `base_dir` resolves relative mesh paths. Throws InputError naming the field.
[[nodiscard]] Scene parse_scene(std::string_view toml_text, std::string_view name,
                                const std::filesystem::path& base_dir, std::span<const Override> overrides = {});

// Reads a scene file, or a built-in scene by name ("default", ...), with overrides applied.
[[nodiscard]] Scene load_scene(std::string_view file_or_builtin, std::span<const Override> overrides = {});

// The names of the scene's [case.NAME] tables, in name order.
[[nodiscard]] std::vector<std::string> scene_cases(std::string_view file_or_builtin);

}  // namespace softlab::solver
