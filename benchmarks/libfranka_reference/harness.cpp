// Runs libfranka's own joint position command path (ControlLoop<JointPositions>::convertMotion:
// lowpassFilter, then limitRate) on commands read from stdin, one line of 7 numbers per 1 ms
// cycle, starting at rest at the first line; prints the desired state q_d, dq_d, ddq_d (21
// numbers) per cycle. Argument: the cutoff frequency, Hz (>= kMaxCutoffFrequency: no low-pass).
// Built by benchmarks/libfranka_reference.py against libfranka's sources; not part of the project.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <franka/lowpass_filter.h>
#include <franka/rate_limiting.h>

int main(int argc, char** argv) {
  const double cutoff = std::atof(argv[1]);
  std::array<double, 7> q_d{}, dq_d{}, ddq_d{}, q_c{};
  bool first = true;
  while (true) {
    for (auto& value : q_c) {
      if (!(std::cin >> value)) return 0;
    }
    if (first) {
      q_d = q_c;
      first = false;
    }
    if (cutoff < franka::kMaxCutoffFrequency) {
      for (size_t i = 0; i < 7; i++) {
        q_c[i] = franka::lowpassFilter(franka::kDeltaT, q_c[i], q_d[i], cutoff);
      }
    }
    q_c = franka::limitRate(franka::kMaxJointVelocity, franka::kMaxJointAcceleration,
                            franka::kMaxJointJerk, q_c, q_d, dq_d, ddq_d);
    std::array<double, 7> dq{}, ddq{};
    for (size_t i = 0; i < 7; i++) {
      dq[i] = (q_c[i] - q_d[i]) / franka::kDeltaT;
      ddq[i] = (dq[i] - dq_d[i]) / franka::kDeltaT;
    }
    q_d = q_c;
    dq_d = dq;
    ddq_d = ddq;
    for (const auto* row : {&q_d, &dq_d, &ddq_d}) {
      for (double value : *row) std::printf("%.17g ", value);
    }
    std::printf("\n");
  }
}
