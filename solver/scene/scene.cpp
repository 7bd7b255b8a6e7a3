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

// A mesh file named in a scene: beside the scene file, else in the repository's mesh folder.
std::filesystem::path resolve_mesh_file(Fields& f, const toml::node* node, const std::string& mesh_file,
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
    f.fail(node, "file", "mesh file '" + mesh_file + "' not found (looked in " + base_dir.string() +
                             " and " + mesh_dir().string() + ")");
  return p;
}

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
    src.file = resolve_mesh_file(f, t->get("file"), mesh_file, base_dir);
  }
  f.finish();
  return src;
}

std::vector<BodySpec> read_body(const toml::table& t, const std::string& path, std::string_view file,
                                const std::filesystem::path& base_dir) {
  BodySpec b;
  Fields f(t, path, file);
  // copies = [nx, ny, nz] with spacing = [sx, sy, sz]: a lattice of identical bodies.
  int copies[3] = {1, 1, 1};
  if (const toml::node* n = f.get("copies")) {
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) f.fail(n, "copies", "must be an array of 3 integers");
    for (int c = 0; c < 3; ++c) {
      const toml::node* e = a->get(c);
      if (!e->is_integer() || *e->value<std::int64_t>() < 1 || *e->value<std::int64_t>() > 1000)
        f.fail(n, "copies", "must be 3 integers in 1..1000");
      copies[c] = static_cast<int>(*e->value<std::int64_t>());
    }
  }
  const Vec3d spacing = f.vec3("spacing", Vec3d::Ones());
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
  if (const toml::table* s = f.table("breathing")) {
    Fields g(*s, path + ".breathing", file);
    b.breathing.period = g.number("period", 0);
    g.positive("period", b.breathing.period);
    b.breathing.n_min = g.number("N_min", 0);
    b.breathing.n_max = g.number("N_max", 0);
    g.non_negative("N_min", b.breathing.n_min);
    if (!(b.breathing.n_max >= b.breathing.n_min))
      g.fail(s->get("N_max"), "N_max", "must be >= N_min (got " + fmt(b.breathing.n_max) + ")");
    b.breathing.seed = static_cast<std::uint64_t>(g.integer("seed", 1));
    g.finish();
  }
  if (const toml::table* s = f.table("lung")) {
    Fields g(*s, path + ".lung", file);
    auto& l = b.lung;
    l.on = true;
    l.a = g.number("a", l.a);
    l.b = g.number("b", l.b);
    l.d = g.number("d", l.d);
    l.c_inh = g.number("c_inh", l.c_inh);
    l.c_exh = g.number("c_exh", l.c_exh);
    l.pressure_range = g.number("pressure_range", l.pressure_range);
    l.frames_per_phase = g.integer("frames_per_phase", l.frames_per_phase);
    l.n_inh = g.number("N_inh", l.n_inh);
    l.n_exh = g.number("N_exh", l.n_exh);
    l.n_unit = g.number("N_unit", l.n_unit);
    g.positive("a", l.a);
    g.non_negative("b", l.b);
    g.positive("d", l.d);
    g.positive("pressure_range", l.pressure_range);
    if (l.frames_per_phase < 1) g.fail(s->get("frames_per_phase"), "frames_per_phase", "must be >= 1");
    g.non_negative("N_inh", l.n_inh);
    g.non_negative("N_exh", l.n_exh);
    g.positive("N_unit", l.n_unit);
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
  std::vector<BodySpec> out;
  if (copies[0] * copies[1] * copies[2] == 1) return {b};
  for (int z = 0; z < copies[2]; ++z)
    for (int y = 0; y < copies[1]; ++y)
      for (int x = 0; x < copies[0]; ++x) {
        BodySpec c = b;
        c.name = b.name + "_" + std::to_string(out.size());
        c.translate += Vec3d(x * spacing.x(), y * spacing.y(), z * spacing.z());
        out.push_back(std::move(c));
      }
  return out;
}

ColliderSpec read_collider(const toml::table& t, const std::string& path, std::string_view file,
                           const std::filesystem::path& base_dir) {
  ColliderSpec c;
  Fields f(t, path, file);
  c.kind = f.choice("type", c.kind,
                    std::array{std::pair{std::string_view("plane"), ColliderSpec::Kind::plane},
                               std::pair{std::string_view("sphere"), ColliderSpec::Kind::sphere},
                               std::pair{std::string_view("mesh"), ColliderSpec::Kind::mesh}});
  if (!t.get("type")) f.fail(&t, "type", "missing (plane, sphere or mesh)");
  c.name = f.string("name", c.kind == ColliderSpec::Kind::plane    ? "plane"
                            : c.kind == ColliderSpec::Kind::sphere ? "sphere"
                                                                   : "mesh");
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
  } else if (c.kind == ColliderSpec::Kind::sphere) {
    c.center = f.vec3("center", c.center);
    c.radius = f.number("radius", c.radius);
    f.positive("radius", c.radius);
    c.radii = f.vec3("radii", Vec3d::Constant(c.radius));
    if (!(c.radii.minCoeff() > 0)) f.fail(t.get("radii"), "radii", "every semi-axis must be > 0");
    if (const toml::node* n = f.get("inside")) {
      if (!n->is_boolean()) f.fail(n, "inside", "must be true or false");
      c.inside = *n->value<bool>();
    }
  } else {
    const std::string mesh_file = f.string("file", "");
    if (mesh_file.empty()) f.fail(&t, "file", "missing (the collider's mesh file)");
    c.file = resolve_mesh_file(f, t.get("file"), mesh_file, base_dir);
    c.scale = f.number("scale", c.scale);
    f.positive("scale", c.scale);
    c.translate = f.vec3("translate", c.translate);
    c.exact = f.choice("mode", true,
                       std::array{std::pair{std::string_view("triangles"), true},
                                  std::pair{std::string_view("points"), false}});
    c.threshold = f.number("threshold", c.threshold);
    f.positive("threshold", c.threshold);
    c.depth = f.number("depth", c.depth);
    f.positive("depth", c.depth);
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

namespace {

constexpr std::array kPresets{
    Preset{"teschner_solids", "3.3.1", "A versatile and robust model for geometrically complex deformable solids", "default", {1, 0, 1, 1}},
    Preset{"eberhardt_cloth", "3.3.2", "A fast, flexible, particle-system model for cloth draping", "cloth", {1, 0, 0, 1}},
    Preset{"bhat_video_cloth", "3.3.3", "Estimating cloth simulation parameters from video", "cloth", {1, 0, 0, 1}},
    Preset{"underwater_cloth", "3.3.4", "Underwater cloth simulation with fractional derivatives", "cloth", {1, 1, 0, 1}},
    Preset{"position_based", "3.3.5", "Position based dynamics", "default", {1, 0, 1, 1}},
    Preset{"soft_characters", "3.3.6", "Soft articulated characters with fast contact handling", "default", {1, 0, 1, 1}},
    Preset{"primo", "3.3.7", "PriMo: coupled prisms for intuitive surface modeling", "default", {1, 0, 1, 1}},
};

std::string expand_key(const std::string& key) {
  static const std::array<std::pair<std::string_view, std::string_view>, 24> kShort{{
      {"alpha", "body.weights.alpha"}, {"beta", "body.weights.beta"}, {"gamma", "body.weights.gamma"},
      {"delta", "body.weights.delta"}, {"mass", "body.mass"}, {"ks", "body.spring.ks"},
      {"kd", "body.spring.kd"}, {"damping", "body.spring.damping"}, {"h", "body.sph.h"},
      {"k", "body.sph.k"}, {"mu", "body.sph.mu"}, {"rho0", "body.sph.rho0"},
      {"pressure_form", "body.sph.pressure_form"}, {"N", "body.pressure.N"},
      {"volume", "body.pressure.volume"}, {"area", "body.pressure.area"}, {"dt", "simulation.dt"},
      {"frames", "simulation.frames"}, {"substeps", "simulation.substeps"},
      {"integrator", "simulation.integrator"}, {"backend", "simulation.backend"},
      {"max_speed", "simulation.max_speed"}, {"contact_distance", "simulation.contact_distance"},
      {"collider_mode", "collider.mode"},
  }};
  for (const auto& [k, path] : kShort)
    if (k == key) return std::string(path);
  return key;
}

// The TOML value of an override's text: integer, float, boolean, else string.
void set_value(toml::table& t, const std::string& key, const std::string& text) {
  if (text == "true" || text == "false") {
    t.insert_or_assign(key, text == "true");
    return;
  }
  char* end = nullptr;
  const long long i = std::strtoll(text.c_str(), &end, 10);
  if (!text.empty() && end && *end == '\0') {
    t.insert_or_assign(key, static_cast<std::int64_t>(i));
    return;
  }
  const double d = std::strtod(text.c_str(), &end);
  if (!text.empty() && end && *end == '\0') {
    t.insert_or_assign(key, d);
    return;
  }
  t.insert_or_assign(key, text);
}

void set_path(toml::table& t, std::string_view path, const std::string& text, const std::string& full_key) {
  const auto dot = path.find('.');
  const std::string head(path.substr(0, dot));
  if (head.empty()) throw InputError("--set " + full_key + ": empty key");
  if (dot == std::string_view::npos) return set_value(t, head, text);
  const std::string_view rest = path.substr(dot + 1);
  toml::node* n = t.get(head);
  if (n && n->is_array()) {  // [[body]] or [[collider]]: every entry
    toml::array& arr = *n->as_array();
    if (head == "collider" && rest == "mode") {  // only mesh colliders have a mode
      for (auto& e : arr)
        if (toml::table* et = e.as_table(); et && et->get("type") && et->get("type")->value_or(std::string()) == "mesh")
          set_path(*et, rest, text, full_key);
      return;
    }
    for (auto& e : arr)
      if (toml::table* et = e.as_table()) set_path(*et, rest, text, full_key);
    return;
  }
  if (!n) n = t.insert_or_assign(head, toml::table{}).first->second.as_table();
  if (!n->is_table()) throw InputError("--set " + full_key + ": '" + head + "' is not a table in this scene");
  set_path(*n->as_table(), rest, text, full_key);
}

std::string node_text(const toml::node& n) {
  if (n.is_string()) return *n.value<std::string>();
  if (n.is_boolean()) return *n.value<bool>() ? "true" : "false";
  if (n.is_integer()) return std::to_string(*n.value<std::int64_t>());
  if (n.is_floating_point()) {
    std::ostringstream s;
    s.precision(17);
    s << *n.value<double>();
    return s.str();
  }
  throw InputError("a case's values must be numbers, booleans or strings");
}

void apply_override(toml::table& root, const Override& o, std::string_view scene_name, int depth = 0) {
  if (o.key == "case") {
    const toml::table* cases = root.get_as<toml::table>("case");
    const toml::table* c = cases ? cases->get_as<toml::table>(o.value) : nullptr;
    if (!c) {
      std::string names;
      if (cases)
        for (auto&& [k, v] : *cases) names += (names.empty() ? "" : ", ") + std::string(k.str());
      throw InputError(std::string(scene_name) + ": no [case." + o.value + "] in this scene" +
                       (names.empty() ? std::string(" (it has no cases)") : " (cases: " + names + ")"));
    }
    if (depth > 0) throw InputError(std::string(scene_name) + ": [case." + o.value + "] may not name another case");
    const toml::table copy = *c;
    for (auto&& [k, v] : copy) {
      try {
        apply_override(root, {std::string(k.str()), node_text(v)}, scene_name, depth + 1);
      } catch (const InputError& e) {
        throw InputError(std::string(scene_name) + ": [case." + o.value + "]: " + e.what());
      }
    }
    return;
  }
  if (o.key == "preset") {
    for (const Preset& p : kPresets)
      if (p.name == o.value) {
        const auto num = [](double v) { return node_text(toml::value<double>(v)); };
        apply_override(root, {"alpha", num(p.weights.alpha)}, scene_name, depth + 1);
        apply_override(root, {"beta", num(p.weights.beta)}, scene_name, depth + 1);
        apply_override(root, {"gamma", num(p.weights.gamma)}, scene_name, depth + 1);
        apply_override(root, {"delta", num(p.weights.delta)}, scene_name, depth + 1);
        return;
      }
    std::string names;
    for (const Preset& p : kPresets) names += (names.empty() ? "" : ", ") + std::string(p.name);
    throw InputError("--set preset=" + o.value + ": unknown preset (expected one of: " + names + ")");
  }
  set_path(root, expand_key(o.key), o.value, o.key);
}

Scene read_scene(const toml::table& root, std::string_view name, const std::filesystem::path& base_dir);

}  // namespace

Override parse_override(std::string_view a) {
  const auto eq = a.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError("--set '" + std::string(a) + "': expected KEY=VALUE");
  return {std::string(a.substr(0, eq)), std::string(a.substr(eq + 1))};
}

std::span<const Preset> presets() { return kPresets; }

Scene parse_scene(std::string_view toml_text, std::string_view name,
                  const std::filesystem::path& base_dir, std::span<const Override> overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(std::string(name) + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  for (const Override& o : overrides) apply_override(root, o, name);
  if (overrides.empty()) return read_scene(root, name, base_dir);
  try {
    return read_scene(root, name, base_dir);
  } catch (const InputError& e) {  // say which changes the refused value may come from
    std::string list;
    for (const Override& o : overrides) list += (list.empty() ? "" : " ") + o.key + "=" + o.value;
    throw InputError(std::string(e.what()) + " (with " + list + ")");
  }
}

namespace {

Scene read_scene(const toml::table& root, std::string_view name, const std::filesystem::path& base_dir) {
  Scene scene;
  Fields top(root, "", name);
  if (const toml::node* cases = top.get("case"))
    if (!cases->is_table()) top.fail(cases, "case", "must be a table of named cases ([case.NAME])");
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
    scene.contact_distance = f.number("contact_distance", scene.contact_distance);
    f.non_negative("contact_distance", scene.contact_distance);
    scene.contact_restitution = f.number("contact_restitution", scene.contact_restitution);
    if (scene.contact_restitution < 0 || scene.contact_restitution > 1)
      f.fail(sim->get("contact_restitution"), "contact_restitution", "must be in [0, 1]");
    scene.contact_backend = f.string("contact_backend", scene.contact_backend);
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
      for (BodySpec& b : read_body(*arr->get(i)->as_table(), "body[" + std::to_string(i) + "]", name, base_dir))
        scene.bodies.push_back(std::move(b));
  }
  if (const toml::node* colliders = top.get("collider")) {
    const toml::array* arr = colliders->as_array();
    if (!arr || !arr->is_array_of_tables())
      top.fail(colliders, "collider", "must be an array of tables ([[collider]])");
    for (std::size_t i = 0; i < arr->size(); ++i)
      scene.colliders.push_back(
          read_collider(*arr->get(i)->as_table(), "collider[" + std::to_string(i) + "]", name, base_dir));
  }
  top.finish();
  if (scene.bodies.empty()) top.fail(&root, "body", "the scene has no [[body]]");
  return scene;
}

struct SceneText {
  std::string text, name;
  std::filesystem::path base_dir, source;
};

SceneText scene_text(std::string_view file_or_builtin) {
  for (const BuiltinScene& b : builtin_scenes())
    if (b.name == file_or_builtin) return {std::string(b.text), "<built-in " + std::string(b.name) + ">", mesh_dir(), {}};
  const std::filesystem::path path(file_or_builtin);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) || ec) {
    std::string names;
    for (const BuiltinScene& b : builtin_scenes()) names += (names.empty() ? "" : ", ") + std::string(b.name);
    throw InputError(std::string(file_or_builtin) + ": no such scene file or built-in scene (built-in: " + names + ")");
  }
  return {read_file_bytes(path), path.string(), path.parent_path(), path};
}

}  // namespace

Scene load_scene(std::string_view file_or_builtin, std::span<const Override> overrides) {
  const SceneText t = scene_text(file_or_builtin);
  Scene s = parse_scene(t.text, t.name, t.base_dir, overrides);
  s.source = t.source;
  return s;
}

std::vector<std::string> scene_cases(std::string_view file_or_builtin) {
  const SceneText t = scene_text(file_or_builtin);
  std::vector<std::string> names;
  try {
    const toml::table root = toml::parse(t.text, t.name);
    if (const toml::table* cases = root.get_as<toml::table>("case"))
      for (auto&& [k, v] : *cases) names.emplace_back(k.str());
  } catch (const toml::parse_error&) {
    (void)load_scene(file_or_builtin);  // reports the parse error with its line
  }
  return names;
}

}  // namespace softlab
