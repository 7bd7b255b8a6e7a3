// SPDX-License-Identifier: MIT
// softlab-render: offscreen pictures of mesh frames (OBJ/PLY written by softlab run/sweep
// --frames-out), rendered by Mesa's OSMesa software OpenGL and written as PNG with libpng.
// Several frame sets side by side make one strip, like the seed's figures (frames 100, 1000,
// ..., 6000 of one experiment); the scene's mesh colliders (the wine glass) are drawn as glass.
//
//   softlab-render --scene wine_glass --out strip.png f100.obj f1000.obj f2000.obj ...
// Each positional argument is one tile; several files in one argument, separated by '+',
// share a tile (the two lungs).
#include "core/exit_status.hpp"
#include "core/files.hpp"
#include "solver/collision/collision.hpp"
#include "solver/mesh/mesh_io.hpp"
#include "solver/scene/scene.hpp"

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <png.h>
#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace softlab;

struct Drawable {
  Mesh mesh;
  std::vector<Vec3d> normals;  // per point, area-weighted
  std::array<float, 4> colour;
};

void compute_normals(Drawable& d) {
  d.normals.assign(d.mesh.points.size(), Vec3d::Zero());
  for (const Triangle& t : d.mesh.triangles) {
    const Vec3d n = (d.mesh.points[t[1]] - d.mesh.points[t[0]]).cross(d.mesh.points[t[2]] - d.mesh.points[t[0]]);
    for (Index v : t) d.normals[v] += n;
  }
  for (auto& n : d.normals) n = n.norm() > 0 ? Vec3d(n.normalized()) : Vec3d::UnitY();
}

void draw(const Drawable& d) {
  glColor4fv(d.colour.data());
  glBegin(GL_TRIANGLES);
  for (const Triangle& t : d.mesh.triangles)
    for (Index v : t) {
      glNormal3d(d.normals[v].x(), d.normals[v].y(), d.normals[v].z());
      glVertex3d(d.mesh.points[v].x(), d.mesh.points[v].y(), d.mesh.points[v].z());
    }
  glEnd();
}

// Column-major look-at view matrix (the GLU formula, without GLU).
std::array<double, 16> look_at(const Vec3d& eye, const Vec3d& centre, const Vec3d& up) {
  const Vec3d f = (centre - eye).normalized();
  const Vec3d s = f.cross(up).normalized();
  const Vec3d u = s.cross(f);
  return {s.x(), u.x(), -f.x(), 0, s.y(),       u.y(),       -f.y(),     0,
          s.z(), u.z(), -f.z(), 0, -s.dot(eye), -u.dot(eye), f.dot(eye), 1};
}

// The PNG is made in memory, then written as every softlab output is (core/files.hpp): never
// onto a device or through a link the user did not name, a failure an IoError.
void write_png(const std::string& file, int width, int height, const std::vector<unsigned char>& rgba) {
  std::string bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw IoError(file + ": PNG encoding failed");
  }
  png_set_write_fn(
      png, &bytes,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
      },
      [](png_structp) {});
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = height - 1; y >= 0; --y)  // OpenGL's first row is the bottom one
    png_write_row(png, const_cast<png_bytep>(rgba.data() + std::size_t(y) * std::size_t(width) * 4));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  files::Output::user(file).write_atomic(bytes);
}

std::vector<std::string> split_plus(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto p = s.find('+', start);
    out.push_back(s.substr(start, p - start));
    if (p == std::string::npos) break;
    start = p + 1;
  }
  return out;
}

// Camera, light and materials for one tile: the whole scene in view from `up`'s usual side.
void set_up_view(int size, const Vec3d& centre, double radius, char up) {
  glViewport(0, 0, size, size);
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double near = 0.1 * radius, far = 10 * radius, half = 0.42 * near;  // ~45° field of view
  glFrustum(-half, half, -half, half, near, far);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();  // the light is set in eye space: from the upper right, behind the viewer
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  const std::array<float, 4> light{0.4f, 1.0f, 0.8f, 0.0f}, ambient{0.25f, 0.25f, 0.25f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light.data());
  // y up: from the front and a little above; z up (the head mesh): from its face, three-quarters.
  const auto view = up == 'z' ? look_at(centre + radius * Vec3d(0.9, -2.2, 0.5), centre, Vec3d::UnitZ())
                              : look_at(centre + radius * Vec3d(0.0, 0.9, 2.3), centre, Vec3d::UnitY());
  glLoadMatrixd(view.data());
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient.data());
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_NORMALIZE);
}

int render(const std::string& scene_name, const std::vector<std::string>& tiles, const std::string& out, int size,
           char up) {
  if (tiles.empty()) throw InputError("no frames given");
  std::vector<Drawable> environment;
  if (!scene_name.empty()) {
    const Scene scene = load_scene(scene_name);
    for (const ColliderSpec& c : scene.colliders) {
      if (c.kind != ColliderSpec::Kind::mesh) continue;
      Drawable d{read_mesh(c.file), {}, {0.75f, 0.85f, 0.95f, 0.35f}};
      remove_unreferenced_points(d.mesh);
      scale(d.mesh, c.scale);
      translate(d.mesh, c.translate);
      compute_normals(d);
      environment.push_back(std::move(d));
    }
  }
  std::vector<std::vector<Drawable>> bodies(tiles.size());
  Vec3d lo = Vec3d::Constant(1e300), hi = Vec3d::Constant(-1e300);
  const auto grow = [&](const Mesh& m) {
    for (const auto& p : m.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  };
  for (const auto& e : environment) grow(e.mesh);
  for (std::size_t k = 0; k < tiles.size(); ++k)
    for (const std::string& f : split_plus(tiles[k])) {
      Drawable d{read_mesh(f), {}, {0.85f, 0.35f, 0.25f, 1.0f}};
      compute_normals(d);
      grow(d.mesh);
      bodies[k].push_back(std::move(d));
    }
  const Vec3d centre = 0.5 * (lo + hi);
  const double radius = 0.5 * (hi - lo).norm();

  std::vector<unsigned char> tile(std::size_t(size) * std::size_t(size) * 4);
  std::unique_ptr<std::remove_pointer_t<OSMesaContext>, decltype(&OSMesaDestroyContext)> ctx(
      OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr), &OSMesaDestroyContext);
  if (!ctx || !OSMesaMakeCurrent(ctx.get(), tile.data(), GL_UNSIGNED_BYTE, size, size))
    throw IoError("OSMesa: cannot create an offscreen context, so no picture can be written");
  const int width = size * int(tiles.size());
  std::vector<unsigned char> strip(std::size_t(width) * std::size_t(size) * 4);

  for (std::size_t k = 0; k < tiles.size(); ++k) {
    set_up_view(size, centre, radius, up);
    for (const Drawable& d : bodies[k]) draw(d);
    glEnable(GL_BLEND);  // the glass last, see-through, not hiding what is behind it
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const Drawable& d : environment) draw(d);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glFinish();
    for (int y = 0; y < size; ++y)
      std::copy_n(tile.data() + std::size_t(y) * std::size_t(size) * 4, std::size_t(size) * 4,
                  strip.data() + (std::size_t(y) * std::size_t(width) + k * std::size_t(size)) * 4);
  }
  write_png(out, width, size, strip);
  std::printf("%s: %d x %d, %zu tile(s)\n", out.c_str(), width, size, tiles.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"softlab-render: mesh frames to a PNG strip, offscreen (Mesa OSMesa), one tile per argument"};
  std::string scene, out = "frames.png";
  std::vector<std::string> tiles;
  int size = 360;
  std::string up = "y";
  app.add_option("frames", tiles, "Mesh files (OBJ/PLY), one tile each; join files of one tile with '+'")->required();
  app.add_option("--scene", scene, "Draw this scene's mesh colliders (e.g. the wine glass) as glass");
  app.add_option("--out", out, "PNG file")->capture_default_str();
  app.add_option("--size", size, "Tile size in pixels")->capture_default_str()->check(CLI::Range(16, 4096));
  app.add_option("--up", up, "The meshes' up axis (the head mesh has z up)")
      ->capture_default_str()
      ->check(CLI::IsMember({"y", "z"}));
  // The exit statuses are softlab's (softlab --help): 1 bad input, 2 bad usage, 5 a file not written.
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return 2;
  }
  try {
    return render(scene, tiles, out, size, up[0]);
  } catch (...) {
    return report_current_exception("softlab-render");
  }
}
