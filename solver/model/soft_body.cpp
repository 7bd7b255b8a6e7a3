// SPDX-License-Identifier: MIT
#include "solver/model/soft_body.hpp"

#include <algorithm>
#include <limits>

namespace softlab::inline solver {

std::shared_ptr<const BodyTopology> share_topology(std::vector<Triangle> triangles, MeshTopology mesh,
                                                   std::vector<std::vector<Index>> caps, std::vector<Index> user_point,
                                                   std::vector<Index> user_triangle) {
  auto t = std::make_shared<BodyTopology>();
  t->user_point = std::move(user_point);
  t->user_triangle = std::move(user_triangle);
  t->triangles = std::move(triangles);
  t->mesh = std::move(mesh);
  t->caps = std::move(caps);
  const Csr& pe = t->mesh.point_edges;
  t->spring_ends.offsets = pe.offsets;
  t->spring_ends.items.resize(pe.items.size());
  if (t->mesh.edges.size() > (std::numeric_limits<Index>::max() - 2) / 3)
    throw InputError("a body of " + std::to_string(t->mesh.edges.size()) + " springs is more than " +
                     std::to_string((std::numeric_limits<Index>::max() - 2) / 3) + " (32-bit spring indices)");
  for (std::size_t i = 0; i < pe.rows(); ++i)
    for (Index k = pe.offsets[i]; k < pe.offsets[i + 1]; ++k) {
      const Index e = pe.items[k];
      t->spring_ends.items[k] = 2 * e + (t->mesh.edges[e][0] == i ? 0 : 1);
    }
  // Each point's second ends, then its first ends, in spring_ends' order (BodyTopology::spring_gather).
  Csr& gather = t->spring_gather;
  gather.offsets.assign(2 * pe.rows() + 1, 0);
  gather.items.reserve(pe.items.size());
  for (std::size_t i = 0; i < pe.rows(); ++i)
    for (const Index side : {1, 0}) {
      for (const Index end : t->spring_ends.row(i))
        if ((end & 1) == side) gather.items.push_back(3 * (end >> 1));
      gather.offsets[2 * i + 2 - side] = static_cast<Index>(gather.items.size());
    }
  return t;
}

template <class Real>
void share_identical_topologies(std::vector<SoftBody<Real>>& bodies) {
  std::vector<std::size_t> distinct;  // the first body of each topology
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    SoftBody<Real>& b = bodies[k];
    bool shared = false;
    for (std::size_t j : distinct)
      if (bodies[j].shape->same_as(*b.shape, bodies[j].size(), b.size())) {
        b.shape = bodies[j].shape;
        shared = true;
        break;
      }
    if (!shared) distinct.push_back(k);
  }
}

template void share_identical_topologies<float>(std::vector<SoftBody<float>>&);
template void share_identical_topologies<double>(std::vector<SoftBody<double>>&);

}  // namespace softlab::solver
