// SPDX-License-Identifier: MIT
// A built-in scene, FRAMES frames, then the state hash: the same number `softlab run SCENE
// --frames FRAMES` prints, from the installed libraries and data.
#include <solver/world/world.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "default";
  const int frames = argc > 2 ? std::atoi(argv[2]) : 10;
  try {
    const softlab::Scene scene = softlab::load_scene(name);
    softlab::World<double> world(scene);
    for (int f = 0; f < frames; ++f) world.advance_frame();
    std::printf("state hash: %016llx\n", static_cast<unsigned long long>(world.state_hash()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_scene: %s\n", e.what());
    return 1;
  }
  return 0;
}
