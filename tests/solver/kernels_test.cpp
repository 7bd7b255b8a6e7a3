// SPDX-License-Identifier: MIT
// The force kernels (each spring and triangle evaluated once, then gathered per point) against
// the per-endpoint evaluation they replace, written out here as the reference: every point
// sums its springs' and triangles' terms itself. Three meshes (a UV sphere, an icosphere, an
// open head with its caps), both damping forms, deformed and moving states.
#include "run/thread_limit.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/forces/sph_force.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/kernels/parallel.hpp"
#include "solver/kernels/point_simd.hpp"
#include "solver/kernels/scans.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/mesh/mesh_io.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/world.hpp"
#include "test_util.hpp"

#include <iostream>
#include <random>

namespace softlab {
namespace {

template <class Real>
std::vector<Vec3<Real>> reference_springs(const SoftBody<Real>& b, Real dt) {
  const Real ks = static_cast<Real>(b.spec().ks), kd = static_cast<Real>(b.spec().kd);
  std::vector<Vec3<Real>> f(b.size(), Vec3<Real>::Zero());
  for (std::size_t i = 0; i < b.size(); ++i)
    for (Index e : b.topology().point_edges.row(i)) {
      const auto [p, q] = b.topology().edges[e];
      const Index j = p == i ? q : p;  // the spring seen from point i
      const Vec3<Real> d = b.x[j] - b.x[i], dv = b.v[j] - b.v[i];
      const Real len = d.norm();
      if (len > 0) {
        const Vec3<Real> dir = d / len;
        f[i] += ks * (len - b.rest_length()[e]) * dir;                               // 3.50
        if (b.spec().damping == DampingForm::axial) f[i] += kd * dv.dot(dir) * dir;  // 2.4
      }
      if (b.spec().damping == DampingForm::isotropic) f[i] += kd * dt * dv;  // 3.51
    }
  return f;
}

template <class Real>
std::vector<Vec3<Real>> reference_pressure(const SoftBody<Real>& b) {
  const Real p = static_cast<Real>(b.gas_n) / body_volume<Real>(b, b.x);
  std::vector<Vec3<Real>> f(b.size(), Vec3<Real>::Zero());
  for (std::size_t i = 0; i < b.size(); ++i)
    for (Index t : b.topology().point_triangles.row(i)) {
      const Triangle& tri = b.triangles()[t];
      f[i] += p / Real(3) * Real(0.5) * (b.x[tri[1]] - b.x[tri[0]]).cross(b.x[tri[2]] - b.x[tri[0]]);
    }
  return f;
}

// The SPH force of eqs. 3.54–3.56 as one loop per point over its neighbour list.
template <class Real>
std::vector<Vec3<Real>> reference_sph(const SoftBody<Real>& b) {
  const SphKernels<Real> kern(static_cast<Real>(b.spec().sph_h));
  const Real m = b.point_mass(), mu = static_cast<Real>(b.spec().sph_mu);
  std::vector<Vec3<Real>> f(b.size(), Vec3<Real>::Zero());
  for (std::size_t i = 0; i < b.size(); ++i) {
    Vec3<Real> fp = Vec3<Real>::Zero(), fv = Vec3<Real>::Zero();
    for (Index j : b.neighbors.row(i)) {
      const Vec3<Real> r = b.x[i] - b.x[j];
      const Real len = r.norm(), q = kern.h - len;
      const Real pl = b.spec().sph_form == SphPressureForm::symmetric ? b.pressure[i] + b.pressure[j]
                                                                      : b.pressure[i] - b.pressure[j];
      if (len > 0) fp += m * pl / (2 * b.density[j]) * kern.spiky_grad * q * q / len * r;
      fv += mu * m / b.density[j] * kern.visc_lap * q * (b.v[j] - b.v[i]);
    }
    f[i] = m / b.density[i] * (fp + fv);
  }
  return f;
}

template <class Real>
SoftBody<Real> moving_body(const Mesh& mesh, DampingForm damping, unsigned seed) {
  BodySpec spec = springs_only(80.0, 0.3, 1.0);
  spec.damping = damping;
  spec.pressure_n = 3.0;
  SoftBody<Real> b = make_soft_body<Real>(spec, mesh, "grid");
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& x : b.x) x += Vec3d(noise(rng), noise(rng), noise(rng)).cast<Real>();
  for (auto& v : b.v) v = (10.0 * Vec3d(noise(rng), noise(rng), noise(rng))).cast<Real>();
  return b;
}

// max_i |a_i − b_i| / max_i |b_i|
template <class Real>
double relative_difference(const std::vector<Vec3<Real>>& a, const std::vector<Vec3<Real>>& b) {
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff = std::max(diff, static_cast<double>((a[i] - b[i]).norm()));
    scale = std::max(scale, static_cast<double>(b[i].norm()));
  }
  return diff / scale;
}

std::vector<std::pair<std::string, Mesh>> meshes() {
  Mesh head = read_mesh(std::string(SOFTLAB_SOURCE_DIR) + "/data/meshes/mannequin_head_4700.obj");
  return {{"uv_sphere", uv_sphere(32, 63, 0.5)}, {"icosphere", icosphere(4, 0.5)}, {"open head", head}};
}

template <class Real>
void check_kernels(double tolerance) {
  for (const auto& [name, mesh] : meshes())
    for (DampingForm damping : {DampingForm::axial, DampingForm::isotropic}) {
      const SoftBody<Real> b = moving_body<Real>(mesh, damping, 3);
      SCOPED_TRACE(name + (damping == DampingForm::axial ? " axial" : " isotropic"));
      EXPECT_EQ(b.caps().empty(), name != "open head");
      const Real dt = Real(1e-3);
      std::vector<Vec3<Real>> springs(b.size(), Vec3<Real>::Constant(Real(7)));  // overwritten
      set_spring_forces<Real>(b, b.x, b.v, Real(1), dt, springs);
      EXPECT_LE(relative_difference(springs, reference_springs(b, dt)), tolerance);
      std::vector<Vec3<Real>> added(b.size(), Vec3<Real>::Zero());
      accumulate_spring_forces<Real>(b, b.x, b.v, Real(1), dt, added);
      EXPECT_EQ(added, springs);  // accumulating into zeros == overwriting, to the bit
      // A constant last term (gravity) added in the gather == a pass of its own, to the bit.
      const Vec3<Real> g(Real(0.25), Real(-9.81), Real(1e-3));
      std::vector<Vec3<Real>> with_g(b.size(), Vec3<Real>::Constant(Real(7)));
      set_spring_forces<Real>(b, b.x, b.v, Real(1), dt, with_g, g);
      for (Vec3<Real>& fi : added) fi += g;
      EXPECT_EQ(with_g, added);
      EXPECT_NE(with_g, springs);

      std::vector<Vec3<Real>> pressure(b.size(), Vec3<Real>::Zero());
      accumulate_pressure_forces<Real>(b, b.x, Real(1), pressure);
      if (b.caps().empty()) {  // (the caps' fans are the same code as before, not re-derived here)
        EXPECT_LE(relative_difference(pressure, reference_pressure(b)), tolerance);
      }
      EXPECT_GT(relative_difference(pressure, std::vector<Vec3<Real>>(b.size(), Vec3<Real>::Zero())), 0.0);
      std::vector<Vec3<Real>> pressure_g(b.size(), Vec3<Real>::Zero());
      if (b.caps().empty()) {
        accumulate_pressure_forces<Real>(b, b.x, Real(1), pressure_g, g);
        for (Vec3<Real>& fi : pressure) fi += g;
        EXPECT_EQ(pressure_g, pressure);
        // Its gather held and run block by block (the integration's pass) == the whole, to the bit.
        std::vector<Vec3<Real>> blocks(b.size(), Vec3<Real>::Zero());
        const PressureGather<Real> gather = prepare_pressure_forces<Real>(b, b.x, Real(1), g);
        for (std::size_t begin = 0, n = 1; begin < b.size(); begin += n, n = 2 * n + 1)
          gather(blocks, begin, std::min(b.size(), begin + n));
        EXPECT_EQ(blocks, pressure_g);
      } else {  // the caps' forces follow the gather, so the constant cannot join it
        EXPECT_THROW(accumulate_pressure_forces<Real>(b, b.x, Real(1), pressure_g, g), InternalError);
        EXPECT_THROW((void)prepare_pressure_forces<Real>(b, b.x, Real(1)), InternalError);
      }
    }
}

TEST(Kernels, SpringAndPressureForcesEqualThePerEndpointEvaluationInDouble) { check_kernels<double>(1e-12); }
TEST(Kernels, SpringAndPressureForcesEqualThePerEndpointEvaluationInFloat) { check_kernels<float>(1e-5); }

template <class Real>
void check_sph(double tolerance) {
  for (SphPressureForm form : {SphPressureForm::symmetric, SphPressureForm::seed_difference}) {
    BodySpec spec = springs_only(80.0, 0.3, 1.0);
    spec.weights = {1.0, 1.0, 0.0, 0.0};
    spec.sph_h = 0.4;  // about 100 neighbours: lists span two blocks of pairs
    spec.sph_k = 200.0;
    spec.sph_mu = 0.05;
    spec.sph_form = form;
    SoftBody<Real> b = make_soft_body<Real>(spec, icosphere(3, 0.5), "grid");
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 0.01);
    for (auto& x : b.x) x += Vec3d(noise(rng), noise(rng), noise(rng)).cast<Real>();
    for (auto& v : b.v) v = (10.0 * Vec3d(noise(rng), noise(rng), noise(rng))).cast<Real>();
    find_sph_neighbors<Real>(b, b.x);
    compute_sph_density<Real>(b, b.x);
    std::size_t longest = 0;
    for (std::size_t i = 0; i < b.size(); ++i) longest = std::max(longest, b.neighbors.row_size(i));
    ASSERT_GT(longest, 64u);  // lists longer than one block of pairs
    std::vector<Vec3<Real>> f(b.size(), Vec3<Real>::Zero());
    accumulate_sph_forces<Real>(b, b.x, b.v, Real(1), f);
    EXPECT_LE(relative_difference(f, reference_sph(b)), tolerance);
  }
}

TEST(Kernels, SphForcesEqualThePerPairEvaluation) {
  check_sph<double>(1e-12);
  check_sph<float>(1e-5);
}

// A spring body is stored as given (no point renumbering), so springs to random points join
// ends anywhere in memory; a 40,962-point icosphere splits into many blocks of points. Both give
// the reference's forces, and 1 and 2 threads give the same bits.
TEST(Kernels, SpringForcesDoNotDependOnHowFarApartInMemoryTheEndsAre) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  const std::size_t n = 20000;
  std::vector<Vec3d> points(n);
  for (auto& p : points) p = Vec3d(coordinate(rng), coordinate(rng), coordinate(rng));
  std::vector<Edge> springs;
  std::uniform_int_distribution<Index> anywhere(0, Index(n - 1));
  for (Index i = 0; i < n; ++i) {
    springs.push_back({i, Index((i + 1) % n)});
    if (const Index j = anywhere(rng); j != i) springs.push_back({i, j});
  }
  BodySpec spec = springs_only(80.0, 0.3, 1.0);
  std::vector<std::pair<std::string, SoftBody<double>>> bodies;
  bodies.emplace_back("random springs", make_spring_body<double>(spec, points, springs, "grid"));
  bodies.emplace_back("icosphere(6)", moving_body<double>(icosphere(6, 0.5), DampingForm::axial, 4));
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& x : bodies.front().second.x) x += Vec3d(noise(rng), noise(rng), noise(rng));
  for (auto& v : bodies.front().second.v) v = 10.0 * Vec3d(noise(rng), noise(rng), noise(rng));
  for (const auto& [name, b] : bodies) {
    SCOPED_TRACE(name);
    std::vector<std::vector<Vec3d>> by_threads;
    for (int threads : {1, 2}) {
      const ThreadLimit limit(threads);
      by_threads.emplace_back(b.size(), Vec3d::Constant(7.0));
      set_spring_forces<double>(b, b.x, b.v, 1.0, 1e-3, by_threads.back());
    }
    EXPECT_LE(relative_difference(by_threads[0], reference_springs(b, 1e-3)), 1e-12);
    EXPECT_EQ(by_threads[0], by_threads[1]);
  }
}

// The kernels' scalar twins for the scope of one of these (point_simd::set_enabled).
struct ScalarKernels {
  ScalarKernels() { point_simd::set_enabled(false); }
  ~ScalarKernels() { point_simd::set_enabled(true); }
  ScalarKernels(const ScalarKernels&) = delete;
  ScalarKernels& operator=(const ScalarKernels&) = delete;
};

// The spring kernel: the AVX-512 path (where built) gives the scalar twin's bits for every count
// of springs around its 8-spring vectors (the springs after the last eight take the scalar loop),
// for springs at the arrays' last point (its load must not read past the array) and for a
// zero-length spring, in both damping forms.
TEST(Kernels, TheSpringKernelTwinsGiveTheSameBits) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
  const std::size_t points = 37;
  std::vector<Vec3d> x(points);
  for (Vec3d& p : x) p = {coordinate(rng), coordinate(rng), coordinate(rng)};
  std::uniform_int_distribution<Index> anywhere(0, Index(points - 1));
  for (std::size_t n : {1, 7, 8, 9, 16, 23, 100})
    for (DampingForm damping : {DampingForm::axial, DampingForm::isotropic}) {
      std::vector<Edge> springs{{0, Index(points - 1)}};
      while (springs.size() < n) {
        const Edge e{anywhere(rng), anywhere(rng)};
        if (e[0] != e[1]) springs.push_back(e);
      }
      BodySpec spec = springs_only(80.0, 0.3, 1.0);
      spec.damping = damping;
      SoftBody<double> b = make_spring_body<double>(spec, x, springs, "grid");
      for (Vec3d& v : b.v) v = {coordinate(rng), coordinate(rng), coordinate(rng)};
      const Edge& mid = b.topology().edges[b.topology().edges.size() / 2];
      b.x[mid[1]] = b.x[mid[0]];  // no direction
      std::vector<Vec3d> simd(points, Vec3d::Constant(7.0)), twin = simd;
      set_spring_forces<double>(b, b.x, b.v, 1.5, 1e-3, simd);
      {
        const ScalarKernels scalar;
        set_spring_forces<double>(b, b.x, b.v, 1.5, 1e-3, twin);
      }
      EXPECT_TRUE(simd == twin) << b.topology().edges.size() << " springs";
      EXPECT_NE(simd, std::vector<Vec3d>(points, Vec3d::Constant(7.0)));
    }
#if SOFTLAB_POINT_AVX512
  std::cout << "[ checked  ] the AVX-512 spring kernel against the scalar one\n";
#endif
}

// The bounds of a block of points (solver/kernels/scans.hpp), where built: exactly each component's
// least and greatest position and largest speed magnitude, for every block length around the
// pass's 8-point vectors and with negative coordinates; not finite when one coordinate is NaN or
// infinite, wherever it sits.
TEST(Kernels, ThePointBoxIsTheExactBoundsOfItsBlock) {
#if SOFTLAB_POINT_AVX512
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coordinate(-4.0, 2.0);
  for (std::size_t n : {1, 2, 7, 8, 9, 16, 23, 100, 512}) {
    std::vector<double> x(3 * n), v(3 * n);
    for (double& c : x) c = coordinate(rng);
    for (double& c : v) c = coordinate(rng);
    const std::optional<PointBox<double>> box = point_box(x.data(), v.data(), n);
    ASSERT_TRUE(box.has_value());
    EXPECT_TRUE(box->finite) << n;
    for (int c = 0; c < 3; ++c) {
      double lo = x[c], hi = x[c], vm = 0;
      for (std::size_t i = 0; i < n; ++i) {
        lo = std::min(lo, x[3 * i + c]);
        hi = std::max(hi, x[3 * i + c]);
        vm = std::max(vm, std::abs(v[3 * i + c]));
      }
      EXPECT_EQ(box->lo[c], lo) << n << " points, component " << c;
      EXPECT_EQ(box->hi[c], hi) << n << " points, component " << c;
      EXPECT_EQ(box->v_max[c], vm) << n << " points, component " << c;
    }
    for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()})
      for (std::size_t k : {std::size_t{0}, 3 * n / 2, 3 * n - 1})
        for (std::vector<double>* a : {&x, &v}) {
          const double keep = (*a)[k];
          (*a)[k] = bad;
          EXPECT_FALSE(point_box(x.data(), v.data(), n)->finite) << n << " points, coordinate " << k;
          (*a)[k] = keep;
        }
  }
  point_simd::set_enabled(false);
  EXPECT_FALSE(point_box<double>(nullptr, nullptr, 0).has_value());  // the scalar build's answer
  point_simd::set_enabled(true);
#else
  EXPECT_FALSE(point_box<double>(nullptr, nullptr, 0).has_value());
#endif
}

// The AVX-512 paths of the spring and pressure kernels (solver/kernels/point_simd.hpp), where built,
// against their scalar twins: the same forces to the bit, on every mesh, damping form and
// variant (overwrite or accumulate, a constant added or not, enclosed or bounding-box volume),
// and the same trajectories.
TEST(Kernels, TheSimdPathsGiveTheScalarTwinsBits) {
  const Vec3d g(0.25, -9.81, 1e-3);
  const auto forces = [&g](const SoftBody<double>& b) {
    std::vector<std::vector<Vec3d>> out(5, std::vector<Vec3d>(b.size(), Vec3d::Constant(0.5)));
    set_spring_forces<double>(b, b.x, b.v, 1.5, 1e-3, out[0]);
    set_spring_forces<double>(b, b.x, b.v, 1.5, 1e-3, out[1], g);
    accumulate_spring_forces<double>(b, b.x, b.v, 1.5, 1e-3, out[2]);
    accumulate_pressure_forces<double>(b, b.x, 0.75, out[3]);
    if (b.caps().empty()) accumulate_pressure_forces<double>(b, b.x, 0.75, out[4], g);
    return out;
  };
  for (const auto& [name, mesh] : meshes())
    for (DampingForm damping : {DampingForm::axial, DampingForm::isotropic})
      for (VolumeMode volume : {VolumeMode::enclosed, VolumeMode::bounding_box}) {
        SCOPED_TRACE(name + (volume == VolumeMode::enclosed ? " enclosed" : " bounding box"));
        SoftBody<double> b = moving_body<double>(mesh, damping, 9);
        b.change_settings(
            [volume](auto& s) { s.spec.volume = volume; });  // bounding box: the normals' pass without the volume sum
        const auto& edges = b.topology().edges;
        for (std::size_t e : {std::size_t{0}, edges.size() / 2}) b.x[edges[e][1]] = b.x[edges[e][0]];  // no direction
        const auto simd = forces(b);
        const ScalarKernels scalar;
        const auto twin = forces(b);
        for (std::size_t k = 0; k < simd.size(); ++k) EXPECT_TRUE(simd[k] == twin[k]) << "forces " << k;
      }
  for (const Scene& scene : {load_scene("default"), default_scene_as_icosphere(4)}) {
    const auto hash = [&scene] {
      World<double> w(scene);
      for (int f = 0; f < 30; ++f) w.advance_frame();
      return w.state_hash();
    };
    const std::uint64_t simd = hash();
    const ScalarKernels scalar;
    EXPECT_EQ(simd, hash()) << scene.name;
  }
#if SOFTLAB_POINT_AVX512
  std::cout << "[ checked  ] the AVX-512 paths against the scalar twins\n";
#else
  std::cout << "[ skipped  ] this build has no AVX-512 paths: both runs took the scalar ones\n";
#endif
}

// The enclosed volume now comes from the pressure force's pass over the triangles (with their
// normals); it is still the divergence-theorem sum Σ p0 · (p1 × p2) / 6 of the plain expression
// over deterministic_sum's split, to the bit: in the AVX-512 path and the scalar twin, on 1 and
// 2 threads, on meshes of one block (162 points) to several hundred (40,962).
TEST(Kernels, TheEnclosedVolumeIsThePlainDivergenceTheoremSum) {
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int sub : {2, 4, 6}) {
    Mesh mesh = icosphere(sub, 0.5);
    for (auto& p : mesh.points) p += Vec3d(noise(rng) - 3.0, noise(rng), noise(rng) + 1.0);  // off the origin
    const std::span<const Vec3d> x = mesh.points;
    const std::span<const Triangle> tris = mesh.triangles;
    const double plain =
        deterministic_sum(tris.size(), 0.0,
                          [&](std::size_t t) { return x[tris[t][0]].dot(x[tris[t][1]].cross(x[tris[t][2]])); }) /
        6.0;
    const double ball = 4.0 / 3.0 * 3.14159265358979 * 0.125;
    EXPECT_NEAR(plain, ball, 0.05 * ball) << sub;  // an inscribed polyhedron: a little less
    for (bool simd : {true, false})
      for (int threads : {1, 2}) {
        point_simd::set_enabled(simd);
        const ThreadLimit limit(threads);
        EXPECT_EQ(enclosed_volume<double>(x, tris), plain) << sub << (simd ? " simd " : " scalar ") << threads;
        point_simd::set_enabled(true);
      }
  }
}

TEST(Kernels, IdenticalBodiesShareOneTopology) {
  World<double> w(space_blobs_scene(27));
  ASSERT_EQ(w.bodies().size(), 27u);
  for (const auto& b : w.bodies()) EXPECT_EQ(b.shape.get(), w.bodies().front().shape.get());
  World<double> two(load_scene("default"));
  EXPECT_EQ(two.bodies().front().shape.use_count(), 1);
}

}  // namespace
}  // namespace softlab
