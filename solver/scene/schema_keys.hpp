// SPDX-License-Identifier: MIT
// The scene schema's declarations (internal to the scene reader; schema.hpp is the public view).
// One line per key: key<&Struct::field>(name, --set name, unit, check, doc[, choices,
// applies_to]); the type, the setter and the default come from the field itself.
#pragma once

#include "solver/scene/scene.hpp"
#include "solver/scene/schema.hpp"
#include "solver/scene/toml_fields.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <type_traits>

namespace softlab::inline solver::schema {

// A value as read from TOML, before it is stored in its field.
struct Value {
  double number = 0;
  std::int64_t integer = 0;
  std::string text;
  Vec3d vec = Vec3d::Zero();
  bool boolean = false;
  std::size_t choice = 0;
  std::array<int, 3> counts{1, 1, 1};
};

template <class T>
struct Decl {
  std::string_view name;  // inside its table
  std::string_view short_name;
  KeyType type;
  std::string_view unit;
  Check check;
  std::string_view doc;
  std::span<const Choice> choices;
  std::string_view applies_to;
  void (*set)(T&, const Value&);
  std::optional<double> (*number_of)(const T&);            // for the checks; nullopt: not a number, or unset
  std::string (*show)(const T&, std::span<const Choice>);  // the value as TOML text
};

template <class T>
struct Section {
  std::string_view path;  // "body.spring"
  std::string_view doc;
  std::span<const Decl<T>> keys;
};

template <class M>
struct MemberOf;
template <class C, class V>
struct MemberOf<V C::*> {
  using Class = C;
  using Type = V;
};

template <class V>
constexpr KeyType type_of() {
  if constexpr (std::is_same_v<V, double> || std::is_same_v<V, std::optional<double>>)
    return KeyType::number;
  else if constexpr (std::is_same_v<V, int> || std::is_same_v<V, std::uint64_t>)
    return KeyType::integer;
  else if constexpr (std::is_same_v<V, std::string> || std::is_same_v<V, std::filesystem::path> || is_chosen_v<V>)
    return KeyType::text;
  else if constexpr (std::is_same_v<V, Vec3d>)
    return KeyType::vec3;
  else if constexpr (std::is_same_v<V, bool>)
    return KeyType::boolean;
  else if constexpr (std::is_enum_v<V>)
    return KeyType::choice;
  else {
    static_assert(std::is_same_v<V, std::array<int, 3>>, "a field type the schema cannot read");
    return KeyType::counts;
  }
}

template <class V>
void assign(V& field, const Value& v) {
  if constexpr (std::is_same_v<V, double> || std::is_same_v<V, std::optional<double>>)
    field = v.number;
  else if constexpr (std::is_same_v<V, int>)
    field = static_cast<int>(v.integer);
  else if constexpr (std::is_same_v<V, std::uint64_t>)
    field = static_cast<std::uint64_t>(v.integer);
  else if constexpr (std::is_same_v<V, std::string> || std::is_same_v<V, std::filesystem::path> || is_chosen_v<V>)
    field = v.text;  // a table entry is looked up here (the reader gives its InputError a place)
  else if constexpr (std::is_same_v<V, Vec3d>)
    field = v.vec;
  else if constexpr (std::is_same_v<V, bool>)
    field = v.boolean;
  else if constexpr (std::is_enum_v<V>)
    field = static_cast<V>(v.choice);
  else
    field = v.counts;
}

template <class V>
std::optional<double> number_value(const V& field) {
  if constexpr (std::is_same_v<V, std::optional<double>>)
    return field;
  else if constexpr (std::is_arithmetic_v<V> && !std::is_same_v<V, bool>)
    return static_cast<double>(field);
  else
    return std::nullopt;
}

template <class V>
std::string show_value(const V& field, std::span<const Choice> choices) {
  std::ostringstream s;
  if constexpr (std::is_same_v<V, std::optional<double>>) {
    if (field) s << *field;
  } else if constexpr (std::is_same_v<V, std::string>) {
    if (!field.empty()) s << '"' << field << '"';
  } else if constexpr (is_chosen_v<V>) {
    s << '"' << field.name() << '"';
  } else if constexpr (std::is_same_v<V, std::filesystem::path>) {
    if (!field.empty()) s << '"' << field.string() << '"';
  } else if constexpr (std::is_same_v<V, Vec3d>) {
    s << '[' << field.x() << ", " << field.y() << ", " << field.z() << ']';
  } else if constexpr (std::is_same_v<V, bool>) {
    s << (field ? "true" : "false");
  } else if constexpr (std::is_enum_v<V>) {
    s << '"' << choices[static_cast<std::size_t>(field)].name << '"';
  } else if constexpr (std::is_same_v<V, std::array<int, 3>>) {
    s << '[' << field[0] << ", " << field[1] << ", " << field[2] << ']';
  } else {
    s << field;
  }
  return s.str();
}

template <auto M>
constexpr Decl<typename MemberOf<decltype(M)>::Class> key(std::string_view name, std::string_view short_name,
                                                          std::string_view unit, Check check, std::string_view doc,
                                                          std::span<const Choice> choices = {},
                                                          std::string_view applies_to = {}) {
  using C = typename MemberOf<decltype(M)>::Class;
  using V = typename MemberOf<decltype(M)>::Type;
  return {name,
          short_name,
          type_of<V>(),
          unit,
          check,
          doc,
          choices,
          applies_to,
          [](C& c, const Value& v) { assign(c.*M, v); },
          [](const C& c) { return number_value(c.*M); },
          [](const C& c, std::span<const Choice> ch) { return show_value(c.*M, ch); }};
}

// The choices of the enum keys, in enum order.
inline constexpr std::array<Choice, 2> kDamping{
    {{"axial", "along the spring (eq. 2.4)"}, {"isotropic", "the seed's eq. 3.51"}}};
inline constexpr std::array<Choice, 2> kSphForm{
    {{"symmetric", "Mueller's (L_i + L_j)/2 rho_j"}, {"seed_difference", "eq. 3.54 as printed"}}};
inline constexpr std::array<Choice, 2> kVolume{{{"enclosed", "divergence theorem"}, {"bounding_box", "eq. 3.57's B"}}};
inline constexpr std::array<Choice, 2> kArea{
    {{"third", "a third of each triangle per corner"}, {"full", "the whole area per corner"}}};
inline constexpr std::array<Choice, 2> kMode{
    {{"points", "the seed's vertex points (4.3)"}, {"triangles", "the exact solid"}}};
inline constexpr std::array<Choice, 4> kPreconditioner{
    {{"none", "plain CG"},
     {"jacobi", "the matrix's diagonal"},
     {"block_jacobi", "each point's 3x3 diagonal block"},
     {"incomplete_cholesky", "zero fill-in, refactored every step"}}};
inline constexpr std::array<Choice, 3> kColliderTypes{
    {{"plane", "a half-space: point, normal"},
     {"sphere", "a sphere or ellipsoid: center, radius, radii, inside"},
     {"mesh", "a rigid triangle mesh file: file, mode, threshold, depth"}}};

using C = Check;

inline constexpr std::array kTopKeys{
    key<&Scene::name>("name", "", "", C::none, "the scene's name (CSV and summary file names)"),
    key<&Scene::description>("description", "", "", C::none, "one line for softlab list"),
};
inline constexpr std::array kSimulationKeys{
    key<&Scene::dt>("dt", "dt", "s", C::positive, "time step"),
    key<&Scene::frames>("frames", "frames", "", C::non_negative, "frames to run; one frame = `substeps` steps"),
    key<&Scene::substeps>("substeps", "substeps", "", C::at_least_one, "time steps per frame"),
    key<&Scene::integrator>("integrator", "integrator", "", C::integrator, "time integration"),
    key<&Scene::backend>("backend", "backend", "", C::backend, "neighbour search for SPH"),
    key<&Scene::gravity>("gravity", "gravity", "m/s^2", C::none, "gravitational acceleration"),
    key<&Scene::max_speed>("max_speed", "max_speed", "m/s", C::positive, "faster points stop the run as a blow-up"),
    key<&Scene::min_volume>(
        "min_volume", "min_volume", "", C::non_negative,
        "a body enclosing less than this fraction of its rest volume stops the run as collapsed (0: never)"),
    key<&Scene::cg_tolerance>("cg_tolerance", "", "", C::positive, "backward Euler: relative CG residual"),
    key<&Scene::contact_distance>("contact_distance", "contact_distance", "m", C::non_negative,
                                  "contacts between bodies closer than this; 0: off"),
    key<&Scene::contact_restitution>("contact_restitution", "", "", C::unit_interval,
                                     "fraction of the approaching speed two bodies keep"),
    key<&Scene::contact_backend>("contact_backend", "", "", C::backend, "neighbour search for body contacts"),
    key<&Scene::cg_max_iterations>("cg_max_iterations", "", "", C::at_least_one,
                                   "backward Euler: CG iterations per step"),
    key<&Scene::cg_preconditioner>("cg_preconditioner", "", "", C::none, "backward Euler: CG preconditioner",
                                   kPreconditioner),
    key<&Scene::cg_warm_start>("cg_warm_start", "", "", C::none, "backward Euler: CG starts from the last step's dv"),
    key<&Scene::iterations>("iterations", "iterations", "", C::at_least_one,
                            "xpbd, fast_mass_spring: solver iterations per step"),
};
inline constexpr std::array kBodyKeys{
    key<&BodySpec::copies>("copies", "", "", C::none, "[nx, ny, nz]: a lattice of identical bodies"),
    key<&BodySpec::spacing>("spacing", "", "m", C::none, "the lattice's spacing per axis"),
    key<&BodySpec::name>("name", "", "", C::none, "the body's name in messages"),
    key<&BodySpec::translate>("translate", "", "m", C::none, "moves the mesh after scaling"),
    key<&BodySpec::scale>("scale", "", "", C::positive, "scales the mesh"),
    key<&BodySpec::velocity>("velocity", "", "m/s", C::none, "initial velocity of every point"),
    key<&BodySpec::mass>("mass", "mass", "kg", C::positive, "total, shared equally by the points"),
    key<&BodySpec::added_term>("added_term", "added_term", "", C::force_term,
                               "a force term the program registered (RegisterForceTerm), weighted by epsilon"),
};
inline constexpr std::array kMeshKeys{
    key<&MeshSource::generator>("generator", "", "", C::generator, "a generated mesh (or give file)"),
    key<&MeshSource::file>("file", "", "", C::none, "OBJ or PLY, beside the scene file or in data/meshes"),
    key<&MeshSource::segments>("segments", "", "", C::none, "uv_sphere, lung: meridians"),
    key<&MeshSource::rings>("rings", "", "", C::none, "uv_sphere, lung: latitude bands"),
    key<&MeshSource::subdivisions>("subdivisions", "", "", C::none, "icosphere: subdivisions"),
    key<&MeshSource::side>("side", "", "", C::none, "lung: +1 right lobe, -1 left"),
    key<&MeshSource::divisions>("divisions", "", "", C::none, "floor: quads per side"),
    key<&MeshSource::radius>("radius", "", "m", C::positive, "uv_sphere, icosphere, lung: radius"),
    key<&MeshSource::size>("size", "", "m", C::positive, "floor: edge length"),
    key<&MeshSource::weld>("weld", "", "", C::none, "merge coincident points (an unwelded mesh is refused)"),
    key<&MeshSource::orient>("orient", "", "", C::none, "wind the triangles one way, closed parts outward"),
    key<&MeshSource::close_holes>("close_holes", "", "", C::none,
                                  "with gas: cap each boundary loop of an open mesh with a fan"),
};
inline constexpr std::array kWeightKeys{
    key<&Weights::alpha>("alpha", "alpha", "", C::positive, "body control (mass-spring), eq. 3.1"),
    key<&Weights::beta>("beta", "beta", "", C::non_negative, "fluidity control (SPH), eq. 3.1"),
    key<&Weights::gamma>("gamma", "gamma", "", C::non_negative, "volume control (gas pressure), eq. 3.1"),
    key<&Weights::delta>("delta", "delta", "", C::non_negative, "gravity, eq. 3.1"),
    key<&Weights::epsilon>("epsilon", "epsilon", "", C::non_negative, "the body's added_term, eq. 3.1 extended"),
};
inline constexpr std::array kSpringKeys{
    key<&BodySpec::ks>("ks", "ks", "N/m", C::non_negative, "stiffness per spring"),
    key<&BodySpec::kd>("kd", "kd", "N s/m", C::non_negative, "damping per spring"),
    key<&BodySpec::damping>("damping", "damping", "", C::none, "damping form", kDamping),
};
inline constexpr std::array kSphKeys{
    key<&BodySpec::sph_h>("h", "h", "m", C::positive, "support radius"),
    key<&BodySpec::sph_k>("k", "k", "", C::non_negative, "gas constant of eq. 3.53"),
    key<&BodySpec::sph_strength>("strength", "strength", "", C::non_negative,
                                 "fluid strength S, SPH against springs (solver/forces/fluid_strength.hpp); sets k"),
    key<&BodySpec::sph_rho0>("rho0", "rho0", "", C::non_negative,
                             "rest density; omitted: each point's own initial density"),
    key<&BodySpec::sph_mu>("mu", "mu", "", C::non_negative, "viscosity"),
    key<&BodySpec::sph_form>("pressure_form", "pressure_form", "", C::none, "SPH pressure force", kSphForm),
};
inline constexpr std::array kPressureKeys{
    key<&BodySpec::pressure_n>("N", "N", "J", C::non_negative, "nRT"),
    key<&BodySpec::volume>("volume", "volume", "", C::none, "the volume V", kVolume),
    key<&BodySpec::area>("area", "area", "", C::none, "the area each corner carries", kArea),
};
inline constexpr std::array kBreathingKeys{
    key<&BodySpec::Breathing::period>("period", "", "s", C::positive, "N is re-drawn every period"),
    key<&BodySpec::Breathing::n_min>("N_min", "", "J", C::non_negative, "smallest N drawn"),
    key<&BodySpec::Breathing::n_max>("N_max", "", "J", C::none, "largest N drawn (>= N_min)"),
    key<&BodySpec::Breathing::seed>("seed", "", "", C::none, "generator seed, plus the body's index"),
};
inline constexpr std::array kLungKeys{
    key<&BodySpec::Lung::a>("a", "", "", C::positive, "V/V_rest = a + b / (1 + e^-((P - c)/d))"),
    key<&BodySpec::Lung::b>("b", "", "", C::non_negative, "the curve's height"),
    key<&BodySpec::Lung::d>("d", "", "", C::positive, "the curve's width"),
    key<&BodySpec::Lung::c_inh>("c_inh", "", "", C::none, "inhalation: pressure of maximal compliance"),
    key<&BodySpec::Lung::c_exh>("c_exh", "", "", C::none, "exhalation: pressure of maximal compliance"),
    key<&BodySpec::Lung::pressure_range>("pressure_range", "", "", C::positive, "P runs 0 -> range -> 0 per cycle"),
    key<&BodySpec::Lung::frames_per_phase>("frames_per_phase", "", "", C::at_least_one, "frames per half cycle"),
    key<&BodySpec::Lung::n_inh>("N_inh", "", "", C::non_negative, "largest rise of N per frame, seed units"),
    key<&BodySpec::Lung::n_exh>("N_exh", "", "", C::non_negative, "largest fall of N per frame, seed units"),
    key<&BodySpec::Lung::n_unit>("N_unit", "", "J", C::positive, "one seed unit of N"),
};
inline constexpr std::array kColliderKeys{
    key<&ColliderSpec::kind>("type", "", "", C::none, "required", kColliderTypes),
    key<&ColliderSpec::name>("name", "", "", C::none, "the collider's name; default: its type"),
    key<&ColliderSpec::restitution>("restitution", "", "", C::unit_interval,
                                    "fraction of the approaching normal speed returned"),
    key<&ColliderSpec::friction>("friction", "", "", C::non_negative, "Coulomb coefficient on the tangential speed"),
    key<&ColliderSpec::point>("point", "", "m", C::none, "a point on the plane", {}, "plane"),
    key<&ColliderSpec::normal>("normal", "", "", C::none, "the side bodies stay on", {}, "plane"),
    key<&ColliderSpec::center>("center", "", "m", C::none, "the sphere's centre", {}, "sphere"),
    key<&ColliderSpec::radius>("radius", "", "m", C::positive, "the sphere's radius", {}, "sphere"),
    key<&ColliderSpec::radii>("radii", "", "m", C::none, "an ellipsoid's semi-axes; default: radius on every axis", {},
                              "sphere"),
    key<&ColliderSpec::inside>("inside", "", "", C::none, "bodies stay inside it (a rib cage)", {}, "sphere"),
    key<&ColliderSpec::file>("file", "", "", C::none, "the mesh file (required)", {}, "mesh"),
    key<&ColliderSpec::scale>("scale", "", "", C::positive, "scales the mesh", {}, "mesh"),
    key<&ColliderSpec::translate>("translate", "", "m", C::none, "moves the mesh after scaling", {}, "mesh"),
    key<&ColliderSpec::mode>("mode", "collider_mode", "", C::none, "how points meet the mesh", kMode, "mesh"),
    key<&ColliderSpec::threshold>("threshold", "", "m", C::positive, "points: contact distance to a vertex", {},
                                  "mesh"),
    key<&ColliderSpec::depth>("depth", "", "m", C::positive, "triangles: deepest a point gets into a wall in a step",
                              {}, "mesh"),
};

// Sub-tables of [[body]], in reading order (mesh is read first and is required).
inline constexpr Section<Scene> kTop{"", "", kTopKeys};
inline constexpr Section<Scene> kSimulation{"simulation", "time stepping and search", kSimulationKeys};
inline constexpr Section<BodySpec> kBody{"body", "a soft body; [[body]] once per body", kBodyKeys};
inline constexpr Section<MeshSource> kMesh{"body.mesh", "a generator or a file", kMeshKeys};
inline constexpr Section<Weights> kWeights{"body.weights", "eq. 3.1", kWeightKeys};
inline constexpr Section<BodySpec> kSpring{"body.spring", "eqs. 3.49-3.51", kSpringKeys};
inline constexpr Section<BodySpec> kSph{"body.sph", "eqs. 3.52-3.56", kSphKeys};
inline constexpr Section<BodySpec::Breathing> kBreathing{"body.breathing", "seed 5.2: the gas re-drawn",
                                                         kBreathingKeys};
inline constexpr Section<BodySpec::Lung> kLung{"body.lung", "seed chapter 6: the pressure-volume curve", kLungKeys};
inline constexpr Section<BodySpec> kPressure{"body.pressure", "eq. 3.57, P = N / V", kPressureKeys};
inline constexpr Section<ColliderSpec> kCollider{"collider", "a rigid collider; [[collider]] once per collider",
                                                 kColliderKeys};

}  // namespace softlab::solver::schema
