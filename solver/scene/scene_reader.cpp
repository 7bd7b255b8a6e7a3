// SPDX-License-Identifier: MIT
// Reading a scene's TOML through the schema (schema_keys.hpp): each table's keys are read in
// declaration order, each value checked (given or default) with the file, line and field, and
// every key no declaration names is refused.
#include "solver/scene/scene_reader.hpp"

#include "core/limits.hpp"
#include "solver/forces/added_term.hpp"
#include "solver/scene/schema_keys.hpp"

namespace softlab::inline solver {

namespace {

using schema::Decl;
using schema::Section;

schema::Value read_value(const Fields& f, const toml::node* n, std::string_view name, KeyType type,
                         std::span<const Choice> choices) {
  schema::Value v;
  switch (type) {
    case KeyType::number:
      v.number = f.number(n, name);
      break;
    case KeyType::integer:
      v.integer = f.integer(n, name);
      break;
    case KeyType::text:
      v.text = f.string(n, name);
      break;
    case KeyType::choice:
      v.choice = f.choice(n, name, choices);
      break;
    case KeyType::vec3:
      v.vec = f.vec3(n, name);
      break;
    case KeyType::boolean:
      v.boolean = f.boolean(n, name);
      break;
    case KeyType::counts:
      v.counts = f.counts(n, name);
      break;
    case KeyType::table:
      break;
  }
  return v;
}

// A generator's or an added force term's name, which stays a name; the integrator and the backend
// are looked up as they are stored (their fields hold the table entry).
void check_name(const Fields& f, const toml::node* n, std::string_view key, Check check, const std::string& name) {
  try {
    if (check == Check::generator && !name.empty()) (void)find_generator(name);
    if (check == Check::force_term && !name.empty()) (void)find_added_term(name);
  } catch (const InputError& e) {
    f.fail(n, key, e.what());
  }
}

// The physical range of a value by its unit: finite is not enough (a plane at 1e300 m put inf in
// every row). A length or a speed beyond 10^6 (1,000 km, 1,000 km/s) is no soft body's; a time
// step under 10^-12 s never ends. Stiffnesses, energies and plain numbers stop at 10^15.
struct Range {
  double max_abs, min_positive;
};
Range range_of(std::string_view unit) {
  if (unit == "m" || unit == "m/s" || unit == "m/s^2") return {1e6, unit == "m" ? 1e-9 : 0};
  if (unit == "s") return {1e6, 1e-12};
  if (unit == "kg") return {1e12, 1e-15};
  return {1e15, 0};
}

void check_range(const Fields& f, const toml::node* n, std::string_view key, std::string_view unit, double v) {
  const Range r = range_of(unit);
  const std::string u = unit.empty() ? "" : " " + std::string(unit);
  if (!(std::abs(v) <= r.max_abs))
    f.fail(n, key, "must lie within +-" + format_number(r.max_abs) + u + " (got " + format_number(v) + ")");
  if (v > 0 && v < r.min_positive)
    f.fail(n, key, "must be 0 or at least " + format_number(r.min_positive) + u + " (got " + format_number(v) + ")");
}

void check_number(const Fields& f, const toml::node* n, std::string_view key, Check check, double v) {
  const std::string got = " (got " + format_number(v) + ")";
  if (check == Check::positive && !(v > 0)) f.fail(n, key, "must be > 0" + got);
  if (check == Check::non_negative && !(v >= 0)) f.fail(n, key, "must be >= 0" + got);
  if (check == Check::unit_interval && !(v >= 0 && v <= 1)) f.fail(n, key, "must be in [0, 1]" + got);
  if (check == Check::at_least_one && !(v >= 1)) f.fail(n, key, "must be >= 1" + got);
}

// The type name a collider key applies to; other sections have none.
template <class T>
std::string_view entry_type(const T& target) {
  if constexpr (std::is_same_v<T, ColliderSpec>)
    return collider_types()[static_cast<std::size_t>(target.kind)].name;
  else
    return {};
}

template <class T>
void read_keys(Fields& f, const Section<T>& section, T& target) {
  for (const Decl<T>& d : section.keys) {
    if (!d.applies_to.empty() && d.applies_to != entry_type(target)) continue;  // not this type's key
    const toml::node* n = f.get(d.name);
    if (n) {
      const schema::Value v = read_value(f, n, d.name, d.type, d.choices);
      if (d.type == KeyType::text) check_name(f, n, d.name, d.check, v.text);
      if (d.type == KeyType::number) check_range(f, n, d.name, d.unit, v.number);
      if (d.type == KeyType::vec3)
        for (int c = 0; c < 3; ++c) check_range(f, n, d.name, d.unit, v.vec[c]);
      try {
        d.set(target, v);
      } catch (const InputError& e) {  // a name not in its table
        f.fail(n, d.name, e.what());
      }
    }
    if (const std::optional<double> number = d.number_of(target)) check_number(f, n, d.name, d.check, *number);
  }
}

// A sub-table `name` of `parent` read into `target`; `post` checks across its keys. False when absent.
template <class T, class Post>
bool read_table(Fields& parent, std::string_view name, const Section<T>& section, T& target, Post&& post) {
  const toml::table* t = parent.table(name);
  if (!t) return false;
  Fields f(*t, parent.field(name), parent.file());
  read_keys(f, section, target);
  for (const ExclusiveKeys& pair : exclusive_keys()) {  // one thing said two ways: one of them
    const auto key = [](std::string_view full) { return full.substr(full.rfind('.') + 1); };
    if (pair.first.substr(0, pair.first.rfind('.')) == section.path && t->get(key(pair.first)) &&
        t->get(key(pair.second)))
      f.fail(t->get(key(pair.second)), key(pair.second),
             "sets " + std::string(pair.why) + ", as " + std::string(key(pair.first)) + " does; give " +
                 std::string(key(pair.first)) + " or " + std::string(key(pair.second)) + ", not both");
  }
  post(f, *t);
  f.finish();
  return true;
}

template <class T>
bool read_table(Fields& parent, std::string_view name, const Section<T>& section, T& target) {
  return read_table(parent, name, section, target, [](Fields&, const toml::table&) {});
}

MeshSource read_mesh(Fields& body, const std::filesystem::path& base_dir) {
  MeshSource src;
  const bool given = read_table(body, "mesh", schema::kMesh, src, [&](Fields& f, const toml::table& t) {
    if (src.generator.empty() == src.file.empty())
      f.fail(&t, "generator", "give exactly one of 'generator' and 'file'");
    if (!src.file.empty()) src.file = resolve_mesh_file(f, t.get("file"), src.file.string(), base_dir);
  });
  if (!given) body.fail(nullptr, "mesh", "missing (give a generator or a file)");
  return src;
}

std::vector<BodySpec> read_body(const toml::table& t, const std::string& path, std::string_view file,
                                const std::filesystem::path& base_dir) {
  BodySpec b;
  Fields f(t, path, file);
  read_keys(f, schema::kBody, b);
  b.mesh = read_mesh(f, base_dir);
  read_table(f, "weights", schema::kWeights, b.weights);
  read_table(f, "spring", schema::kSpring, b);
  read_table(f, "sph", schema::kSph, b);
  read_table(f, "breathing", schema::kBreathing, b.breathing, [&](Fields& g, const toml::table& s) {
    if (!(b.breathing.n_max >= b.breathing.n_min))
      g.fail(s.get("N_max"), "N_max", "must be >= N_min (got " + format_number(b.breathing.n_max) + ")");
  });
  b.lung.on = read_table(f, "lung", schema::kLung, b.lung);
  read_table(f, "pressure", schema::kPressure, b);
  f.finish();
  // Limits before anything is built: the lattice's bodies, and the points a generator makes.
  const double copies = double(b.copies[0]) * double(b.copies[1]) * double(b.copies[2]);
  if (copies > limit(LimitKind::bodies))
    f.fail(t.get("copies"), "copies",
           "a lattice of " + format_number(copies) + " bodies is over the limit of " +
               format_number(limit(LimitKind::bodies)) + " (" + limit_hint(LimitKind::bodies) + ")");
  if (!b.mesh.generator.empty()) {
    const double points = find_generator(b.mesh.generator).points(b.mesh) * copies;
    if (points > limit(LimitKind::points))
      f.fail(t.get("mesh"), "mesh",
             "generator " + b.mesh.generator + " makes " + format_number(points) + " points" +
                 (copies > 1 ? " over the lattice's copies" : "") + ", over the limit of " +
                 format_number(limit(LimitKind::points)) + " (" + limit_hint(LimitKind::points) + ")");
  }
  return lattice_copies(b);
}

ColliderSpec read_collider(const toml::table& t, const std::string& path, std::string_view file,
                           const std::filesystem::path& base_dir) {
  ColliderSpec c;
  Fields f(t, path, file);
  if (!t.get("type")) f.fail(&t, "type", "missing (" + joined_names(collider_types()) + ")");
  read_keys(f, schema::kCollider, c);
  if (!t.get("name")) c.name = std::string(entry_type(c));
  if (c.kind == ColliderSpec::Kind::plane) {
    const double length = c.normal.norm();  // each component is within 1e15: no overflow
    if (!(length >= 1e-12))
      f.fail(t.get("normal"), "normal", "must not be zero (its length is " + format_number(length) + ")");
    c.normal /= length;
  } else if (c.kind == ColliderSpec::Kind::sphere) {
    if (!t.get("radii")) c.radii = Vec3d::Constant(c.radius);
    if (!(c.radii.minCoeff() > 0)) f.fail(t.get("radii"), "radii", "every semi-axis must be > 0");
  } else {
    if (c.file.empty()) f.fail(&t, "file", "missing (the collider's mesh file)");
    c.file = resolve_mesh_file(f, t.get("file"), c.file.string(), base_dir);
  }
  f.finish();
  return c;
}

// Each entry of the array of tables `key` ([[body]], [[collider]]).
template <class Read>
void read_array(Fields& top, std::string_view key, Read&& read) {
  const toml::node* node = top.get(key);
  if (!node) return;
  const toml::array* arr = node->as_array();
  if (!arr || !arr->is_array_of_tables())
    top.fail(node, key, "must be an array of tables ([[" + std::string(key) + "]])");
  for (std::size_t i = 0; i < arr->size(); ++i)
    read(*arr->get(i)->as_table(), std::string(key) + "[" + std::to_string(i) + "]");
}

}  // namespace

std::filesystem::path resolve_mesh_file(const Fields& f, const toml::node* node, const std::string& mesh_file,
                                        const std::filesystem::path& base_dir) {
  // The non-throwing exists(): a name the file system refuses (too long, say) is "not found".
  const auto exists = [](const std::filesystem::path& q) {
    std::error_code ec;
    return std::filesystem::exists(q, ec) && !ec;
  };
  std::filesystem::path p(mesh_file);
  if (p.is_relative()) {
    const auto beside = base_dir / p;
    p = exists(beside) ? beside : mesh_dir() / p;
  }
  if (!exists(p))
    f.fail(node, "file",
           "mesh file '" + mesh_file + "' not found (" +
               (std::filesystem::path(mesh_file).is_absolute()
                    ? std::string("no such file")
                    : "looked beside the scene, in " + (base_dir.empty() ? "." : base_dir.string()) +
                          ", and in the built-in meshes, " + mesh_dir().string()) +
               ")");
  return p;
}

Scene read_scene(const toml::table& root, std::string_view name, const std::filesystem::path& base_dir) {
  Scene scene;
  Fields top(root, "", name);
  if (const toml::node* cases = top.get("case"))
    if (!cases->is_table()) top.fail(cases, "case", "must be a table of named cases ([case.NAME])");
  read_keys(top, schema::kTop, scene);
  read_table(top, "simulation", schema::kSimulation, scene);
  read_array(top, "body", [&](const toml::table& t, const std::string& path) {
    for (BodySpec& b : read_body(t, path, name, base_dir)) scene.bodies.push_back(std::move(b));
  });
  read_array(top, "collider", [&](const toml::table& t, const std::string& path) {
    scene.colliders.push_back(read_collider(t, path, name, base_dir));
  });
  top.finish();
  if (scene.bodies.empty()) top.fail(&root, "body", "the scene has no [[body]]");
  double points = 0;
  for (const BodySpec& b : scene.bodies)
    if (!b.mesh.generator.empty()) points += find_generator(b.mesh.generator).points(b.mesh);
  check_limit(LimitKind::bodies, static_cast<double>(scene.bodies.size()), std::string(name) + ": the scene's bodies");
  check_limit(LimitKind::points, points, std::string(name) + ": the points its generators make");
  return scene;
}

std::vector<BodySpec> lattice_copies(const BodySpec& b, std::size_t limit) {
  const auto [nx, ny, nz] = b.copies;
  if (nx * ny * nz == 1) return {b};
  std::vector<BodySpec> out;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx && out.size() < limit; ++x) {
        BodySpec c = b;
        c.name = b.name + "_" + std::to_string(out.size());
        c.translate += Vec3d(x * b.spacing.x(), y * b.spacing.y(), z * b.spacing.z());
        out.push_back(std::move(c));
      }
  return out;
}

}  // namespace softlab::solver
