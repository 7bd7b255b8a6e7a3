// SPDX-License-Identifier: MIT
// A built-in scene, FRAMES frames, then the state hash: the same number `softlab run SCENE
// --frames FRAMES` prints, from the installed libraries and data. Each further argument
// KEY=VALUE is a --set assignment: backend=my_grid, integrator=velocity_verlet.
#include <solver/world/world.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "default";
  const int frames = argc > 2 ? std::atoi(argv[2]) : 10;
  try {
    std::vector<softlab::Override> set;
    for (int a = 3; a < argc; ++a) set.push_back(softlab::parse_override(argv[a]));
    const softlab::Scene scene = softlab::load_scene(name, set);
    std::printf("%s: integrator %s, backend %s\n", scene.name.c_str(), scene.integrator.str().c_str(),
                scene.backend.str().c_str());
    softlab::World<double> world(scene);
    for (int f = 0; f < frames; ++f) world.advance_frame();
    std::printf("state hash: %016llx\n", static_cast<unsigned long long>(world.state_hash()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_scene: %s\n", e.what());
    return 1;
  }
  return 0;
}
