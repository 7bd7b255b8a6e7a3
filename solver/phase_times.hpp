// Wall time per phase of a step (seed Fig. 4-20), accumulated over the steps of a frame.
#pragma once

#include <chrono>

namespace softlab {

struct PhaseTimes {
  double neighbors = 0, spring = 0, sph = 0, pressure = 0, gravity = 0, integrate = 0,
         collide = 0, total = 0;  // seconds

  PhaseTimes& operator+=(const PhaseTimes& o) {
    neighbors += o.neighbors; spring += o.spring; sph += o.sph; pressure += o.pressure;
    gravity += o.gravity; integrate += o.integrate; collide += o.collide; total += o.total;
    return *this;
  }
  [[nodiscard]] double forces() const { return neighbors + spring + sph + pressure + gravity; }
};

// Adds the wall time of its scope to one PhaseTimes field.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& into) : into_(into), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    into_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& into_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace softlab
