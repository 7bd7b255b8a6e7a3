// A peer series: the same 1,986-point UV sphere as a pressure soft body in Bullet 3.24's
// btSoftBody, falling onto a static floor, stepped with the same time step beside softlab's
// solver in the same run.
//
//   peer/bullet_softbody/points:1986                          Bullet (single-threaded), float
//   peer/bullet_softbody/points:163842                        the same on the 163,842-point
//                                                             icosphere of the kernels/ rows
//   peer/softlab/springs_pressure_gravity_floor/points:1986/precision:P/threads:T
//   peer/softlab/all_forces/points:1986/precision:P/threads:T  the same plus SPH (grid backend)
//
// Both sides start from the default scene's state and drop onto the floor; the timed steps are
// the first ones after an untimed warm-up, so both time a body in free fall and early contact.
#include "bench/bench_registry.hpp"
#include "run/thread_limit.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world.hpp"

#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <unordered_set>
#include <vector>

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

// `mesh` (before the default scene's translation) as a Bullet pressure body of `mass` kg.
void bullet_softbody(benchmark::State& state, Mesh mesh, double mass) {
  const Scene scene = load_scene("default");
  const double dt = scene.dt;
  translate(mesh, scene.bodies[0].translate);

  btSoftBodyRigidBodyCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btSoftRigidDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, btScalar(-9.81), 0));
  btSoftBodyWorldInfo& info = world.getWorldInfo();
  info.m_gravity = btVector3(0, btScalar(-9.81), 0);
  info.m_sparsesdf.Initialize();

  btStaticPlaneShape floor_shape(btVector3(0, 1, 0), 0);
  btDefaultMotionState floor_motion;
  btRigidBody floor(btRigidBody::btRigidBodyConstructionInfo(0, &floor_motion, &floor_shape));
  world.addRigidBody(&floor);

  btSoftBody* body = from_triangles(info, mesh);
  body->m_materials[0]->m_kLST = btScalar(0.5);
  body->m_cfg.kPR = btScalar(20.0);  // pressure
  body->m_cfg.kDF = btScalar(0.4);   // friction, as the default scene's floor
  body->m_cfg.kDP = btScalar(0.005);
  body->setTotalMass(btScalar(mass));
  world.addSoftBody(body);
  world.stepSimulation(btScalar(dt), 0);  // untimed warm-up step
  for (auto _ : state) world.stepSimulation(btScalar(dt), 0);  // one fixed step of dt
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(mesh.points.size()));
  state.counters["points"] = static_cast<double>(mesh.points.size());
  state.counters["steps_per_second"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                          benchmark::Counter::kIsRate);
  world.removeSoftBody(body);
  delete body;
  world.removeRigidBody(&floor);
}

template <class Real>
void softlab_sphere(benchmark::State& state, bool sph, int threads) {
  const ThreadLimit limit(threads);
  Scene scene = load_scene("default");
  scene.backend = "grid";
  if (!sph) scene.bodies[0].weights.beta = 0;
  World<Real> world(scene);
  world.step();
  for (auto _ : state) world.step();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(world.bodies()[0].size()));
  state.counters["points"] = static_cast<double>(world.bodies()[0].size());
  state.counters["steps_per_second"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                          benchmark::Counter::kIsRate);
}

void register_peer_benchmarks() {
  const double mass = load_scene("default").bodies[0].mass;
  benchmark::RegisterBenchmark("peer/bullet_softbody/points:1986",
                               [mass](benchmark::State& s) { bullet_softbody(s, uv_sphere(32, 63, 0.5), mass); })
      ->Unit(benchmark::kMillisecond)->UseRealTime();
  // The icosphere of kernels/springs_pressure_gravity_floor/points:163842 (its mass scaled with
  // the point count, as there), for the ratio at that size.
  benchmark::RegisterBenchmark("peer/bullet_softbody/points:163842",
                               [mass](benchmark::State& s) { bullet_softbody(s, icosphere(7, 0.5), mass * 163842.0 / 1986.0); })
      ->Unit(benchmark::kMillisecond)->UseRealTime();
  for (bool sph : {false, true})
    for (int threads : {1, 2}) {
      const std::string what = sph ? "all_forces" : "springs_pressure_gravity_floor";
      const std::string suffix = "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(("peer/softlab/" + what + "/points:1986/precision:double" + suffix).c_str(),
                                   [=](benchmark::State& s) { softlab_sphere<double>(s, sph, threads); })
          ->Unit(benchmark::kMillisecond)->UseRealTime();
      benchmark::RegisterBenchmark(("peer/softlab/" + what + "/points:1986/precision:float" + suffix).c_str(),
                                   [=](benchmark::State& s) { softlab_sphere<float>(s, sph, threads); })
          ->Unit(benchmark::kMillisecond)->UseRealTime();
    }
}

const Registrar registrar(register_peer_benchmarks);

}  // namespace
}  // namespace softlab::bench
