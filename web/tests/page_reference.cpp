// The native runtime's motion for the browser test's controls (web/tests/e2e.mjs): the page's
// WebAssembly runtime must give the same joint positions and rho. Reads control vectors from
// stdin, one per line (comma-separated, the axes' units); writes one line per control: the frame
// count, rho, then every frame's global joint positions (frame-major, x y z per joint), all
// with 17 significant digits. With --time, instead: the time of what the page's runtime does per
// control (the motion, its joint positions, the weights at every aligned frame, rho), 10 rounds
// over the controls, as "native synthesis: X ms per motion, Y us per frame". With --expected,
// instead: one line per control of the expected error (the model's ErrorModel at it): the pose's
// expected, lower, upper, then the control's (nan without an extractor), 17 significant digits.
//   gmi_page_reference [--time | --expected] MODEL.gmi < controls.txt
#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/motion.hpp"

int main(int argc, char** argv) {
  const bool timing = argc == 3 && std::strcmp(argv[1], "--time") == 0;
  const bool expected = argc == 3 && std::strcmp(argv[1], "--expected") == 0;
  if (argc != 2 && !timing && !expected) {
    std::fprintf(stderr, "usage: gmi_page_reference [--time | --expected] MODEL.gmi < controls\n");
    return 2;
  }
  try {
    const auto model = gmi::Model::load(argv[argc - 1]);
    gmi::Synthesizer synth(model);
    std::vector<Eigen::VectorXd> controls;
    std::string line;
    while (std::getline(std::cin, line)) {
      if (line.empty()) continue;
      std::vector<double> v;
      std::stringstream ss(line);
      for (std::string field; std::getline(ss, field, ',');) v.push_back(std::stod(field));
      controls.push_back(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
    }
    if (timing) {
      Eigen::VectorXd b(model->samples());
      volatile double sink = 0;  // keeps the results in use
      long frames = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (int round = 0; round < 10; ++round)
        for (const Eigen::VectorXd& c : controls) {
          const gmi::Motion motion = synth.synthesize(c);
          sink = sink + gmi::joint_positions(motion)(0, 0) + synth.reliability();
          for (int t = 0; t < model->frames(); ++t) {
            synth.weights(t, b);
            sink = sink + b[0];
          }
          frames += motion.frames;
        }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const double motions = 10.0 * static_cast<double>(controls.size());
      std::printf("native synthesis: %.3f ms per motion, %.2f us per frame (%.0f motions, N = %d)\n",
                  ms / motions, 1000 * ms / static_cast<double>(frames), motions, model->samples());
      return 0;
    }
    if (expected) {
      for (const Eigen::VectorXd& c : controls) {
        const gmi::ExpectedError e = model->error_model().measured_at(synth, c);
        std::printf("%.17g %.17g %.17g %.17g %.17g %.17g\n", e.pose.expected, e.pose.lower,
                    e.pose.upper, e.control.expected, e.control.lower, e.control.upper);
      }
      return 0;
    }
    for (const Eigen::VectorXd& c : controls) {
      const gmi::Motion motion = synth.synthesize(c);
      const Eigen::MatrixXd p = gmi::joint_positions(motion);
      std::printf("%d %.17g", motion.frames, synth.reliability());
      for (Eigen::Index f = 0; f < p.rows(); ++f)
        for (Eigen::Index k = 0; k < p.cols(); ++k) std::printf(" %.17g", p(f, k));
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gmi_page_reference: %s\n", e.what());
    return 1;
  }
  return 0;
}
