#include "solver/scene/scene.hpp"

#include "solver/mesh/mesh_io.hpp"
#include "solver/scene/builtin_scenes.hpp"

#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <set>
#include <sstream>

#ifndef SOFTLAB_MESH_DIR
#define SOFTLAB_MESH_DIR "solver/meshes"
#endif

namespace softlab {

namespace {

constexpr std::array kIntegrators{IntegratorKind::forward_euler, IntegratorKind::symplectic_euler,
                                  IntegratorKind::kang_desbrun, IntegratorKind::simplified_implicit,
                                  IntegratorKind::backward_euler, IntegratorKind::rk4};

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A TOML table read field by field. Every key read is remembered, so that finish() can refuse
// keys nobody asked for (a typo must not be silently ignored).
class Fields {
 public:
  Fields(const toml::table& table, std::string path, std::string_view file)
      : table_(table), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const toml::node* node, std::string_view key, const std::string& what) const {
    std::string where(file_);
    const auto& src = node ? node->source() : table_.source();
    if (src.begin.line > 0) where += ":" + std::to_string(src.begin.line);
    throw InputError(where + ": " + field(key) + ": " + what);
  }

  [[nodiscard]] std::string field(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  const toml::node* get(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }

  double number(std::string_view key, double fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    return as_number(n, key);
  }

  std::optional<double> maybe_number(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    return as_number(n, key);
  }

  int integer(std::string_view key, int fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (!n->is_integer()) fail(n, key, "must be an integer");
    const std::int64_t v = *n->value<std::int64_t>();
    if (v < -1000000000LL || v > 1000000000LL) fail(n, key, "integer out of range");
    return static_cast<int>(v);
  }

  std::string string(std::string_view key, std::string fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (!n->is_string()) fail(n, key, "must be a string");
    return *n->value<std::string>();
  }

  Vec3d vec3(std::string_view key, const Vec3d& fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) fail(n, key, "must be an array of 3 numbers");
    Vec3d v;
    for (int c = 0; c < 3; ++c) {
      const toml::node* e = a->get(c);
      if (!e->is_number()) fail(n, key, "must be an array of 3 numbers");
      v[c] = *e->value<double>();
      if (!std::isfinite(v[c])) fail(n, key, "component " + std::to_string(c) + " is not finite");
    }
    return v;
  }

  const toml::table* table(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(n, key, "must be a table");
    return n->as_table();
  }

  template <class Enum, std::size_t N>
  Enum choice(std::string_view key, Enum fallback,
              const std::array<std::pair<std::string_view, Enum>, N>& options) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (!n->is_string()) fail(n, key, "must be a string");
    const std::string s = *n->value<std::string>();
    std::string names;
    for (const auto& [name, value] : options) {
      if (name == s) return value;
      names += (names.empty() ? "" : ", ") + std::string(name);
    }
    fail(n, key, "unknown value '" + s + "' (expected one of: " + names + ")");
  }

  // Checks, each naming the field and the value.
  void positive(std::string_view key, double v) {
    if (!(v > 0)) fail(table_.get(key), key, "must be > 0 (got " + fmt(v) + ")");
  }
  void non_negative(std::string_view key, double v) {
    if (!(v >= 0)) fail(table_.get(key), key, "must be >= 0 (got " + fmt(v) + ")");
  }

  void finish() const {
    for (auto&& [k, v] : table_)
      if (!used_.contains(std::string(k.str())))
        fail(&v, k.str(), "unknown key (check the spelling; see solver/scenes/default.toml)");
  }

 private:
  double as_number(const toml::node* n, std::string_view key) const {
    if (!n->is_number()) fail(n, key, "must be a number");
    const double v = *n->value<double>();
    if (!std::isfinite(v)) fail(n, key, "must be finite (got " + fmt(v) + ")");
    return v;
  }

  const toml::table& table_;
  std::string path_;
  std::string_view file_;
  std::set<std::string> used_;
};

MeshSource read_mesh_source(Fields& parent, std::string_view key, const std::string& path,
                            std::string_view file, const std::filesystem::path& base_dir) {
  MeshSource src;
  const toml::table* t = parent.table(key);
  if (!t) parent.fail(nullptr, key, "missing (give a generator or a file)");
  Fields f(*t, path, file);
  src.generator = f.string("generator", "");
  const std::string mesh_file = f.string("file", "");
  if (src.generator.empty() == mesh_file.empty())
    f.fail(t, "generator", "give exactly one of 'generator' and 'file'");
  src.segments = f.integer("segments", src.segments);
  src.rings = f.integer("rings", src.rings);
  src.subdivisions = f.integer("subdivisions", src.subdivisions);
  src.side = f.integer("side", src.side);
  src.divisions = f.integer("divisions", src.divisions);
  src.radius = f.number("radius", src.radius);
  src.size = f.number("size", src.size);
  f.positive("radius", src.radius);
  f.positive("size", src.size);
  if (!src.generator.empty()) {
    static const std::set<std::string> known{"uv_sphere", "icosphere", "lung", "floor"};
    if (!known.contains(src.generator))
      f.fail(t->get("generator"), "generator",
             "unknown generator '" + src.generator + "' (expected uv_sphere, icosphere, lung, floor)");
  } else {
    std::filesystem::path p(mesh_file);
    if (p.is_relative()) {
      const auto beside = base_dir / p;
      p = std::filesystem::exists(beside) ? beside : mesh_dir() / p;
    }
    if (!std::filesystem::exists(p))
      f.fail(t->get("file"), "file", "mesh file '" + mesh_file + "' not found (looked in " +
                                         base_dir.string() + " and " + mesh_dir().string() + ")");
    src.file = p;
  }
  f.finish();
  return src;
}

BodySpec read_body(const toml::table& t, const std::string& path, std::string_view file,
                   const std::filesystem::path& base_dir) {
  BodySpec b;
  Fields f(t, path, file);
  b.name = f.string("name", b.name);
  b.mesh = read_mesh_source(f, "mesh", path + ".mesh", file, base_dir);
  b.translate = f.vec3("translate", b.translate);
  b.scale = f.number("scale", b.scale);
  f.positive("scale", b.scale);
  b.velocity = f.vec3("velocity", b.velocity);
  b.mass = f.number("mass", b.mass);
  f.positive("mass", b.mass);

  if (const toml::table* w = f.table("weights")) {
    Fields g(*w, path + ".weights", file);
    b.weights.alpha = g.number("alpha", b.weights.alpha);
    b.weights.beta = g.number("beta", b.weights.beta);
    b.weights.gamma = g.number("gamma", b.weights.gamma);
    b.weights.delta = g.number("delta", b.weights.delta);
    g.positive("alpha", b.weights.alpha);  // eq. 3.1: α > 0
    g.non_negative("beta", b.weights.beta);
    g.non_negative("gamma", b.weights.gamma);
    g.non_negative("delta", b.weights.delta);
    g.finish();
  }
  if (const toml::table* s = f.table("spring")) {
    Fields g(*s, path + ".spring", file);
    b.ks = g.number("ks", b.ks);
    b.kd = g.number("kd", b.kd);
    g.non_negative("ks", b.ks);
    g.non_negative("kd", b.kd);
    b.damping = g.choice("damping", b.damping,
                         std::array{std::pair{std::string_view("axial"), DampingForm::axial},
                                    std::pair{std::string_view("isotropic"), DampingForm::isotropic}});
    g.finish();
  }
  if (const toml::table* s = f.table("sph")) {
    Fields g(*s, path + ".sph", file);
    b.sph_h = g.number("h", b.sph_h);
    b.sph_k = g.number("k", b.sph_k);
    b.sph_rho0 = g.maybe_number("rho0");
    b.sph_mu = g.number("mu", b.sph_mu);
    g.positive("h", b.sph_h);
    g.non_negative("k", b.sph_k);
    if (b.sph_rho0) g.non_negative("rho0", *b.sph_rho0);
    g.non_negative("mu", b.sph_mu);
    b.sph_form = g.choice(
        "pressure_form", b.sph_form,
        std::array{std::pair{std::string_view("symmetric"), SphPressureForm::symmetric},
                   std::pair{std::string_view("seed_difference"), SphPressureForm::seed_difference}});
    g.finish();
  }
  if (const toml::table* s = f.table("pressure")) {
    Fields g(*s, path + ".pressure", file);
    b.pressure_n = g.number("N", b.pressure_n);
    g.non_negative("N", b.pressure_n);
    b.volume = g.choice("volume", b.volume,
                        std::array{std::pair{std::string_view("enclosed"), VolumeMode::enclosed},
                                   std::pair{std::string_view("bounding_box"), VolumeMode::bounding_box}});
    b.area = g.choice("area", b.area,
                      std::array{std::pair{std::string_view("third"), AreaMode::third},
                                 std::pair{std::string_view("full"), AreaMode::full}});
    g.finish();
  }
  f.finish();
  return b;
}

ColliderSpec read_collider(const toml::table& t, const std::string& path, std::string_view file) {
  ColliderSpec c;
  Fields f(t, path, file);
  c.kind = f.choice("type", c.kind,
                    std::array{std::pair{std::string_view("plane"), ColliderSpec::Kind::plane},
                               std::pair{std::string_view("sphere"), ColliderSpec::Kind::sphere}});
  if (!t.get("type")) f.fail(&t, "type", "missing (plane or sphere)");
  c.name = f.string("name", c.kind == ColliderSpec::Kind::plane ? "plane" : "sphere");
  c.restitution = f.number("restitution", c.restitution);
  c.friction = f.number("friction", c.friction);
  if (c.restitution < 0 || c.restitution > 1)
    f.fail(t.get("restitution"), "restitution", "must be in [0, 1] (got " + fmt(c.restitution) + ")");
  f.non_negative("friction", c.friction);
  if (c.kind == ColliderSpec::Kind::plane) {
    c.point = f.vec3("point", c.point);
    c.normal = f.vec3("normal", c.normal);
    if (c.normal.norm() < 1e-12) f.fail(t.get("normal"), "normal", "must not be zero");
    c.normal.normalize();
  } else {
    c.center = f.vec3("center", c.center);
    c.radius = f.number("radius", c.radius);
    f.positive("radius", c.radius);
  }
  f.finish();
  return c;
}

}  // namespace

std::string_view to_string(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::forward_euler: return "forward_euler";
    case IntegratorKind::symplectic_euler: return "symplectic_euler";
    case IntegratorKind::kang_desbrun: return "kang_desbrun";
    case IntegratorKind::simplified_implicit: return "simplified_implicit";
    case IntegratorKind::backward_euler: return "backward_euler";
    case IntegratorKind::rk4: return "rk4";
  }
  return "?";
}

std::optional<IntegratorKind> integrator_from_string(std::string_view s) {
  for (IntegratorKind k : kIntegrators)
    if (to_string(k) == s) return k;
  return std::nullopt;
}

std::span<const IntegratorKind> all_integrators() { return kIntegrators; }

std::filesystem::path mesh_dir() {
  if (const char* env = std::getenv("SOFTLAB_MESH_DIR")) return env;
  return SOFTLAB_MESH_DIR;
}

Scene parse_scene(std::string_view toml_text, std::string_view name,
                  const std::filesystem::path& base_dir) {
  toml::table root;
  try {
    root = toml::parse(toml_text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(std::string(name) + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  Scene scene;
  Fields top(root, "", name);
  scene.name = top.string("name", scene.name);
  scene.description = top.string("description", "");
  if (const toml::table* sim = top.table("simulation")) {
    Fields f(*sim, "simulation", name);
    scene.dt = f.number("dt", scene.dt);
    f.positive("dt", scene.dt);
    scene.frames = f.integer("frames", scene.frames);
    if (scene.frames < 0) f.fail(sim->get("frames"), "frames", "must be >= 0");
    scene.substeps = f.integer("substeps", scene.substeps);
    if (scene.substeps < 1) f.fail(sim->get("substeps"), "substeps", "must be >= 1");
    const std::string integ = f.string("integrator", std::string(to_string(scene.integrator)));
    if (auto k = integrator_from_string(integ)) scene.integrator = *k;
    else {
      std::string names;
      for (IntegratorKind k2 : kIntegrators) names += (names.empty() ? "" : ", ") + std::string(to_string(k2));
      f.fail(sim->get("integrator"), "integrator", "unknown integrator '" + integ + "' (expected one of: " + names + ")");
    }
    scene.backend = f.string("backend", scene.backend);
    scene.gravity = f.vec3("gravity", scene.gravity);
    scene.max_speed = f.number("max_speed", scene.max_speed);
    f.positive("max_speed", scene.max_speed);
    scene.cg_tolerance = f.number("cg_tolerance", scene.cg_tolerance);
    f.positive("cg_tolerance", scene.cg_tolerance);
    scene.cg_max_iterations = f.integer("cg_max_iterations", scene.cg_max_iterations);
    if (scene.cg_max_iterations < 1)
      f.fail(sim->get("cg_max_iterations"), "cg_max_iterations", "must be >= 1");
    f.finish();
  }
  if (const toml::node* bodies = top.get("body")) {
    const toml::array* arr = bodies->as_array();
    if (!arr || !arr->is_array_of_tables())
      top.fail(bodies, "body", "must be an array of tables ([[body]])");
    for (std::size_t i = 0; i < arr->size(); ++i)
      scene.bodies.push_back(read_body(*arr->get(i)->as_table(), "body[" + std::to_string(i) + "]",
                                       name, base_dir));
  }
  if (const toml::node* colliders = top.get("collider")) {
    const toml::array* arr = colliders->as_array();
    if (!arr || !arr->is_array_of_tables())
      top.fail(colliders, "collider", "must be an array of tables ([[collider]])");
    for (std::size_t i = 0; i < arr->size(); ++i)
      scene.colliders.push_back(
          read_collider(*arr->get(i)->as_table(), "collider[" + std::to_string(i) + "]", name));
  }
  top.finish();
  if (scene.bodies.empty()) top.fail(&root, "body", "the scene has no [[body]]");
  return scene;
}

Scene load_scene(std::string_view file_or_builtin) {
  for (const BuiltinScene& b : builtin_scenes())
    if (b.name == file_or_builtin) {
      Scene s = parse_scene(b.text, "<built-in " + std::string(b.name) + ">", mesh_dir());
      return s;
    }
  const std::filesystem::path path(file_or_builtin);
  if (!std::filesystem::exists(path)) {
    std::string names;
    for (const BuiltinScene& b : builtin_scenes()) names += (names.empty() ? "" : ", ") + std::string(b.name);
    throw InputError(std::string(file_or_builtin) + ": no such scene file or built-in scene (built-in: " + names + ")");
  }
  Scene s = parse_scene(read_file_bytes(path), path.string(), path.parent_path());
  s.source = path;
  return s;
}

}  // namespace softlab
