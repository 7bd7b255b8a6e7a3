// SPDX-License-Identifier: MIT
#include "bench/bullet_body.hpp"

#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cstdint>
#include <unordered_set>

namespace softlab::bench {

namespace {

// btSoftBodyHelpers::CreateFromTriMesh's body, built the same way (a link per distinct edge in
// the order the triangles meet them, a face per triangle, randomised constraints), with a hash
// set of the edges seen where it keeps an n × n array of flags (27 GB at 163,842 points).
btSoftBody* from_triangles(btSoftBodyWorldInfo& info, const Mesh& mesh) {
  std::vector<btVector3> vtx;
  for (const Vec3d& p : mesh.points)
    vtx.emplace_back(static_cast<btScalar>(p.x()), static_cast<btScalar>(p.y()), static_cast<btScalar>(p.z()));
  auto* body = new btSoftBody(&info, static_cast<int>(vtx.size()), vtx.data(), nullptr);
  std::unordered_set<std::uint64_t> seen;
  for (const Triangle& t : mesh.triangles) {
    for (int j = 2, k = 0; k < 3; j = k++) {
      const std::uint64_t a = t[j], b = t[k];
      if (seen.insert(std::min(a, b) << 32 | std::max(a, b)).second)
        body->appendLink(static_cast<int>(a), static_cast<int>(b));
    }
    body->appendFace(static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2]));
  }
  body->randomizeConstraints();
  return body;
}

}  // namespace

struct BulletSoftSphere::World {
  btSoftBodyRigidBodyCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btSoftRigidDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btStaticPlaneShape floor_shape{btVector3(0, 1, 0), 0};
  btDefaultMotionState floor_motion;
  btRigidBody floor{btRigidBody::btRigidBodyConstructionInfo(0, &floor_motion, &floor_shape)};
  btSoftBody* body = nullptr;
};

BulletSoftSphere::BulletSoftSphere(const Mesh& mesh, double mass, const BulletMaterial& m)
    : world_(std::make_unique<World>()), triangles_(mesh.triangles) {
  World& w = *world_;
  w.world.setGravity(btVector3(0, btScalar(-9.81), 0));
  btSoftBodyWorldInfo& info = w.world.getWorldInfo();
  info.m_gravity = btVector3(0, btScalar(-9.81), 0);
  info.m_sparsesdf.Initialize();
  w.world.addRigidBody(&w.floor);
  w.body = from_triangles(info, mesh);
  w.body->m_materials[0]->m_kLST = btScalar(m.linear_stiffness);
  w.body->m_cfg.kPR = btScalar(m.pressure);
  w.body->m_cfg.kDF = btScalar(m.friction);
  w.body->m_cfg.kDP = btScalar(m.damping);
  w.body->setTotalMass(btScalar(mass));
  w.world.addSoftBody(w.body);
}

BulletSoftSphere::~BulletSoftSphere() {
  world_->world.removeSoftBody(world_->body);
  delete world_->body;
  world_->world.removeRigidBody(&world_->floor);
}

void BulletSoftSphere::step(double dt) { world_->world.stepSimulation(btScalar(dt), 0); }

std::vector<Vec3d> BulletSoftSphere::positions() const {
  std::vector<Vec3d> out;
  for (int i = 0; i < world_->body->m_nodes.size(); ++i) {
    const btVector3& p = world_->body->m_nodes[i].m_x;
    out.emplace_back(p.x(), p.y(), p.z());
  }
  return out;
}

double BulletSoftSphere::margin() const { return world_->body->getCollisionShape()->getMargin(); }

std::vector<Vec3d> BulletSoftSphere::velocities() const {
  std::vector<Vec3d> out;
  for (int i = 0; i < world_->body->m_nodes.size(); ++i) {
    const btVector3& v = world_->body->m_nodes[i].m_v;
    out.emplace_back(v.x(), v.y(), v.z());
  }
  return out;
}

}  // namespace softlab::bench
