// SPDX-License-Identifier: MIT
#include "run/vtk_frames.hpp"

#include "solver/mesh/generators.hpp"
#include "solver/mesh/mesh_io.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace softlab::inline run {

namespace {

template <class Real>
std::span<const Real> flat(const std::vector<Vec3<Real>>& v) {
  static_assert(sizeof(Vec3<Real>) == 3 * sizeof(Real), "Vec3 arrays are packed triples");
  return {v.empty() ? nullptr : v.data()->data(), 3 * v.size()};
}

Mesh display_mesh(const ColliderSpec& c, const Vec3d& center, double plane_size) {
  Mesh m;
  switch (c.kind) {
    case ColliderSpec::Kind::mesh:
      m = read_mesh(c.file);
      remove_unreferenced_points(m);
      scale(m, c.scale);
      translate(m, c.translate);
      break;
    case ColliderSpec::Kind::sphere: {
      m = icosphere(3, 1.0);
      const Vec3d r = c.radii.minCoeff() > 0 ? c.radii : Vec3d::Constant(c.radius);
      for (Vec3d& p : m.points) p = c.center + p.cwiseProduct(r);
      break;
    }
    case ColliderSpec::Kind::plane: {
      const Vec3d n = c.normal.normalized();
      const Vec3d u = n.unitOrthogonal(), v = n.cross(u);
      const Vec3d o = center - (center - c.point).dot(n) * n;  // the centre's foot on the plane
      const double s = plane_size / 2;
      m.points = {o - s * u - s * v, o + s * u - s * v, o + s * u + s * v, o - s * u + s * v};
      m.triangles = {{0, 1, 2}, {0, 2, 3}};  // wound so the normal is u × v = n
      break;
    }
  }
  return m;
}

}  // namespace

// Every array in the user's numbering of the body's points and triangles (SoftBody::user_point).
template <class Real>
VtkPolyData body_frame(const World<Real>& world, std::size_t k, const ForceBudget<Real>* budget) {
  const SoftBody<Real>& b = world.bodies()[k];
  VtkPolyData d;
  d.time = world.time();
  const std::vector<Vec3<Real>> x = b.in_user_order(b.x);
  d.points = VtkArray::of<Real>("Points", flat(x), 3);
  d.triangles.reserve(3 * b.triangles().size());
  for (const Triangle& t : b.user_triangles()) d.triangles.insert(d.triangles.end(), t.begin(), t.end());
  d.point_data.push_back(VtkArray::of<Real>("velocity", flat(b.in_user_order(b.v)), 3));
  if (b.spec().weights.beta > 0 && b.density.size() == b.size()) {
    d.point_data.push_back(VtkArray::of<Real>("density", std::span<const Real>(b.in_user_order(b.density))));
    d.point_data.push_back(VtkArray::of<Real>("pressure", std::span<const Real>(b.in_user_order(b.pressure))));
  }
  std::vector<std::uint8_t> contact(b.size(), 0);
  for (std::size_t i = 0; i < b.size(); ++i)
    for (const Collider<Real>& c : world.colliders()) {
      Vec3<Real> n;
      if (c.distance(x[i], n) <= Real(kContactDistance)) contact[i] = 1;
    }
  d.point_data.push_back(VtkArray::of<std::uint8_t>("contact", contact));
  if (budget)
    for (std::size_t t = 0; t < kForceTermCount; ++t) {
      const bool computed = t == term_index("collision")
                                ? !world.colliders().empty() || world.scene().contact_distance > 0
                                : term_weight(b.spec(), t) > 0;
      if (computed)
        d.point_data.push_back(VtkArray::of<Real>("force_" + std::string(kForceTerms[t].name),
                                                  flat(b.in_user_order(budget->force(k, t))), 3));
    }
  return d;
}

VtkPolyData collider_surfaces(const Scene& scene, const Vec3d& center, double plane_size) {
  std::vector<double> xyz;
  std::vector<std::int64_t> which;
  VtkPolyData d;
  for (std::size_t k = 0; k < scene.colliders.size(); ++k) {
    const Mesh m = display_mesh(scene.colliders[k], center, plane_size);
    const auto base = static_cast<std::uint32_t>(xyz.size() / 3);
    for (const Vec3d& p : m.points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
    for (const Triangle& t : m.triangles)
      for (Index i : t) d.triangles.push_back(base + i);
    which.insert(which.end(), m.triangles.size(), static_cast<std::int64_t>(k));
  }
  d.points = VtkArray::of<double>("Points", xyz, 3);
  d.cell_data.push_back(VtkArray::of<std::int64_t>("collider", which));
  return d;
}

template <class Real>
VtkSeries<Real>::VtkSeries(files::Folder dir, const World<Real>& world, const std::filesystem::path& csv, int every)
    : dir_(std::move(dir)) {
  const Scene& scene = world.scene();
  nlohmann::ordered_json j;
  j["softlab_frames"] = 1;
  j["scene"] = scene.name;
  j["description"] = scene.description;
  j["precision"] = sizeof(Real) == 8 ? "double" : "float";
  j["frame_seconds"] = scene.dt * scene.substeps;
  j["every"] = every;
  std::error_code ec;
  j["csv"] = csv.empty() ? nlohmann::ordered_json()
                         : nlohmann::ordered_json(std::filesystem::relative(std::filesystem::absolute(csv),
                                                                            std::filesystem::absolute(dir_.path()), ec)
                                                      .generic_string());
  j["series"] = "run.pvd";
  Vec3d lo = Vec3d::Constant(1e300), hi = -lo;
  for (std::size_t k = 0; k < world.bodies().size(); ++k) {
    const SoftBody<Real>& b = world.bodies()[k];
    for (const auto& p : b.x) lo = lo.cwiseMin(p.template cast<double>()), hi = hi.cwiseMax(p.template cast<double>());
    j["bodies"].push_back({{"name", b.spec().name}, {"points", b.size()}, {"triangles", b.triangles().size()}});
  }
  if (world.bodies().empty()) lo = hi = Vec3d::Zero();
  j["colliders"] = nlohmann::ordered_json::array();
  for (const ColliderSpec& c : scene.colliders)
    j["colliders"].push_back({{"name", c.name}, {"type", std::string(collider_types()[std::size_t(c.kind)].name)}});
  if (!scene.colliders.empty()) {
    VtkPolyData surfaces = collider_surfaces(scene, (lo + hi) / 2, 4 * std::max((hi - lo).norm(), 1e-3));
    write_vtp(files::Output::in(dir_, "colliders.vtp"), surfaces);
    j["colliders_file"] = "colliders.vtp";
  }
  files::Output::in(dir_, "run.json").write_atomic(j.dump(2) + "\n");
}

template <class Real>
void VtkSeries<Real>::write(const World<Real>& world, long long frame, const ForceBudget<Real>* budget) {
  for (std::size_t k = 0; k < world.bodies().size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06lld_body%zu.vtp", frame, k);
    write_vtp(files::Output::in(dir_, name), body_frame(world, k, budget));
    entries_.push_back({world.time(), static_cast<int>(k), name});
  }
  write_pvd(files::Output::in(dir_, "run.pvd"), entries_);
}

template VtkPolyData body_frame(const World<float>&, std::size_t, const ForceBudget<float>*);
template VtkPolyData body_frame(const World<double>&, std::size_t, const ForceBudget<double>*);
template class VtkSeries<float>;
template class VtkSeries<double>;

}  // namespace softlab::run
