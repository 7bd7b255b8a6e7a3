// SPDX-License-Identifier: MIT
#include "solver/world/make_body.hpp"

#include "core/activity.hpp"
#include "solver/forces/fluid_strength.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/forces/sph_force.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/mesh/mesh_io.hpp"
#include "solver/mesh/mesh_report.hpp"
#include "solver/mesh/point_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

namespace softlab::inline solver {

Mesh build_mesh(const MeshSource& s, double scale_factor, const Vec3d& offset) {
  Mesh m = s.generator.empty() ? read_mesh(s.file) : find_generator(s.generator).build(s);
  scale(m, scale_factor);
  translate(m, offset);
  return m;
}

template <class Real>
SoftBody<Real> make_soft_body(const BodySpec& spec, neighbors::BackendChoice backend,
                              const neighbors::BackendOptions& options) {
  const Activity doing("building body '" + spec.name + "'");  // named if memory runs out
  return make_soft_body<Real>(spec, build_mesh(spec.mesh, spec.scale, spec.translate), backend, options);
}

namespace {

// The SPH neighbours at rest, into the mesh report; refuses a body whose h makes the count absurd.
void count_sph_neighbours(MeshReport& r, const BodySpec& spec, const Csr& lists) {
  r.has_sph = true;
  r.sph_h = spec.sph_h;
  for (std::size_t i = 0; i < lists.rows(); ++i) r.sph_max = std::max(r.sph_max, lists.row(i).size());
  r.sph_mean = lists.rows() ? static_cast<double>(lists.items.size()) / static_cast<double>(lists.rows()) : 0;
  if (r.sph_mean > kSphNeighboursRefuse) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "body '%s': SPH at h = %.4g m finds %.0f neighbours a point on average (more than %.0f); set "
                  "body.sph.h to about %.3g m for 30",
                  spec.name.c_str(), spec.sph_h, r.sph_mean, kSphNeighboursRefuse, sph_h_for(r, 30));
    throw InputError(line);
  }
}

// State, masses, rest lengths and rest densities of a body whose topology is set.
// The settings are filled here, the one place they change: through `s` while the body, which
// already reads them, is measured at rest; frozen once this returns (no one else holds `s`).
template <class Real>
void init_body(SoftBody<Real>& b, const BodySpec& spec, const std::vector<Vec3d>& points,
               neighbors::BackendChoice backend, const neighbors::BackendOptions& options,
               MeshReport mesh_report = {}) {
  const auto s = std::make_shared<BodySettings<Real>>();
  s->spec = spec;
  s->mesh = std::move(mesh_report);
  s->sph = SphKernels<Real>(static_cast<Real>(spec.sph_h));
  s->backend = backend;
  s->search_options = options;
  b.settings = s;
  b.gas_n = spec.pressure_n;
  const std::size_t n = points.size();
  b.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) b.x[i] = points[i].cast<Real>();
  s->x0 = b.x;
  b.v.assign(n, spec.velocity.cast<Real>());
  b.f.assign(n, Vec3<Real>::Zero());
  b.dv_prev.assign(n, Vec3<Real>::Zero());
  s->point_mass = static_cast<Real>(spec.mass / static_cast<double>(n));
  s->rest_length.resize(b.topology().edges.size());
  for (std::size_t e = 0; e < b.topology().edges.size(); ++e) {
    const auto [i, j] = b.topology().edges[e];
    s->rest_length[e] = (b.x[j] - b.x[i]).norm();
  }
  s->rest_volume = body_volume<Real>(b, b.x);

  if (spec.weights.beta > 0) {
    b.search = backend->make<Real>(options);
    s->rest_density.assign(n, spec.sph_rho0 ? static_cast<Real>(*spec.sph_rho0) : Real(0));
    find_sph_neighbors<Real>(b, b.x);
    count_sph_neighbours(s->mesh, spec, b.neighbors);
    if (spec.sph_strength) {  // k from S, resolved once, before the pressures use it
      s->spec.sph_k = gas_constant_for_strength(b, *spec.sph_strength);
      s->fluid_strength = *spec.sph_strength;
    } else {
      s->fluid_strength = spec.sph_k * fluid_strength_per_k(b);
    }
    compute_sph_density<Real>(b, b.x);
    if (!spec.sph_rho0) {
      s->rest_density = b.density;
      b.pressure.assign(n, Real(0));  // k (ρ − ρ0) at rest: frame 0's state
    }
  }
}

bool has_gas(const BodySpec& spec) {
  return spec.weights.gamma > 0 && (spec.pressure_n > 0 || spec.lung.on || spec.breathing.period > 0);
}

// The mesh's report, and the repairs the scene asked for (mesh.weld, mesh.orient); refuses what a
// soft body cannot be made of, naming the body, the file and the fix. Returns the report.
MeshReport check_and_repair(Mesh& mesh, const BodySpec& spec, const std::string& who) {
  MeshReport r = report_mesh(mesh);
  std::string repairs;
  if (r.unwelded()) {
    if (!spec.mesh.weld)
      throw InputError(who + ": the mesh is not welded: " + std::to_string(r.duplicate_points) + " of " +
                       std::to_string(r.points) + " points coincide with another, so the triangles there share no " +
                       "spring (" + std::to_string(r.edges) + " edges, " + std::to_string(r.welded_edges) +
                       " once welded); set mesh.weld = true to merge them");
    repairs += "welded " + std::to_string(weld(mesh, r.weld_tolerance)) + " point(s); ";
    r = report_mesh(mesh);
  }
  if (spec.mesh.orient && r.orientable) {
    if (const std::size_t flipped = orient(mesh)) repairs += "flipped " + std::to_string(flipped) + " triangle(s); ";
    r = report_mesh(mesh);
  }
  if (!r.orientable) throw InputError(who + ": the mesh cannot be wound one way (a one-sided surface)");
  if (r.miswound)
    throw InputError(who + ": " + std::to_string(r.miswound) + " triangle(s) are wound against their neighbours: " +
                     miswound_list(r) + " (counting from 0); set mesh.orient = true to wind them one way");
  if (has_gas(spec) && !r.closed && !spec.mesh.close_holes) {
    std::string loops;
    for (std::size_t n : r.loops) loops += (loops.empty() ? "" : ", ") + std::to_string(n);
    throw InputError(who + ": the mesh is open (" +
                     (r.loops.empty() ? std::to_string(r.nonmanifold_edges) + " non-manifold edge(s)"
                                      : std::to_string(r.loops.size()) + " boundary loop(s) of " + loops + " edges") +
                     ") and the body has gas (gamma > 0); set mesh.close_holes = true to cap each loop with a fan "
                     "around its centre, or give it no gas");
  }
  if (has_gas(spec) && !r.closed) repairs += "capped " + std::to_string(r.loops.size()) + " boundary loop(s); ";
  if (!repairs.empty()) r.repairs = repairs.substr(0, repairs.size() - 2);
  return r;
}

}  // namespace

template <class Real>
SoftBody<Real> make_soft_body(const BodySpec& spec, const Mesh& mesh_in, neighbors::BackendChoice backend,
                              const neighbors::BackendOptions& options) {
  Mesh mesh = mesh_in;
  const std::string who =
      "body '" + spec.name + "' (" +
      (spec.mesh.file.empty() ? "generator " + spec.mesh.generator : "mesh " + spec.mesh.file.string()) + ")";
  for (std::size_t i = 0; i < mesh.points.size(); ++i)  // placed: scale and translate can carry a point off
    if (!(mesh.points[i].cwiseAbs().maxCoeff() <= 1e6))
      throw InputError(who + ": point " + std::to_string(i) + " lies at " + std::to_string(mesh.points[i].x()) + ", " +
                       std::to_string(mesh.points[i].y()) + ", " + std::to_string(mesh.points[i].z()) +
                       " m after scale and translate, outside the +-1e6 m a scene may span");
  if (mesh.points.empty()) throw InputError(who + ": the mesh has no points (empty body)");
  // Points no triangle uses would be free particles without springs; they are dropped.
  remove_unreferenced_points(mesh);
  if (mesh.points.empty()) throw InputError(who + ": the mesh has no triangles (empty body)");
  MeshReport report = check_and_repair(mesh, spec, who);

  SoftBody<Real> b;
  // Checked in the user's numbering, so an error names the mesh's own triangles and points.
  const MeshTopology user_topology = build_topology(mesh);
  if (!user_topology.consistent_winding)
    throw InputError(who + ": triangles are not consistently wound: " + orientation_fault(mesh));
  if (spec.weights.gamma > 0 && spec.pressure_n > 0 && user_topology.closed() && signed_volume(mesh) <= 0) {
    const std::string fault = orientation_fault(mesh);
    throw InputError(who + (fault.empty() ? ": the closed mesh is wound inward (negative volume); flip its faces "
                                            "or set mesh.orient = true"
                                          : ": the closed mesh encloses no volume: " + fault));
  }
  // Stored so that a point's springs and triangles lie near it in memory (solver/mesh/point_order.hpp).
  Renumbered stored = renumber(mesh, reverse_cuthill_mckee(user_topology, mesh.points));
  MeshTopology topology = build_topology(stored.mesh);
  std::vector<std::vector<Index>> caps;
  if (!topology.closed()) caps = boundary_loops(stored.mesh);
  b.shape = share_topology(stored.mesh.triangles, std::move(topology), std::move(caps), std::move(stored.point_from),
                           std::move(stored.triangle_from));
  init_body(b, spec, stored.mesh.points, backend, options, std::move(report));
  if (has_gas(spec) && !b.caps().empty() && !(b.rest_volume() > 0)) {
    std::ostringstream msg;
    msg << who << ": the mesh, closed by its boundary caps, is flat or wound inward (volume "
        << static_cast<double>(b.rest_volume()) << " m^3); flip its faces or give it no gas";
    throw InputError(msg.str());
  }
  return b;
}

template <class Real>
SoftBody<Real> make_spring_body(const BodySpec& spec, const std::vector<Vec3d>& points, std::vector<Edge> springs,
                                neighbors::BackendChoice backend, const neighbors::BackendOptions& options) {
  if (points.empty()) throw InputError("body '" + spec.name + "': no points (empty body)");
  SoftBody<Real> b;
  b.shape = share_topology({}, spring_topology(points.size(), std::move(springs)), {});
  init_body(b, spec, points, backend, options);
  return b;
}

template SoftBody<float> make_spring_body<float>(const BodySpec&, const std::vector<Vec3d>&, std::vector<Edge>,
                                                 neighbors::BackendChoice, const neighbors::BackendOptions&);
template SoftBody<double> make_spring_body<double>(const BodySpec&, const std::vector<Vec3d>&, std::vector<Edge>,
                                                   neighbors::BackendChoice, const neighbors::BackendOptions&);
template SoftBody<float> make_soft_body<float>(const BodySpec&, neighbors::BackendChoice,
                                               const neighbors::BackendOptions&);
template SoftBody<double> make_soft_body<double>(const BodySpec&, neighbors::BackendChoice,
                                                 const neighbors::BackendOptions&);
template SoftBody<float> make_soft_body<float>(const BodySpec&, const Mesh&, neighbors::BackendChoice,
                                               const neighbors::BackendOptions&);
template SoftBody<double> make_soft_body<double>(const BodySpec&, const Mesh&, neighbors::BackendChoice,
                                                 const neighbors::BackendOptions&);

}  // namespace softlab::solver
