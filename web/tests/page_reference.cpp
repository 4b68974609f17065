// The native runtime's motion for the browser test's controls (web/tests/e2e.mjs): the page's
// WebAssembly runtime must give the same joint positions and rho. Reads control vectors from
// stdin, one per line (comma-separated, the axes' units); writes one line per control: the frame
// count, rho, then every frame's global joint positions (frame-major, x y z per joint), all
// with 17 significant digits.
//   gmi_page_reference MODEL.gmi < controls.txt
#include <Eigen/Core>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "gmi/interp/model.hpp"
#include "gmi/interp/synthesizer.hpp"
#include "gmi/motion/motion.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gmi_page_reference MODEL.gmi < controls\n");
    return 2;
  }
  try {
    const auto model = gmi::Model::load(argv[1]);
    gmi::Synthesizer synth(model);
    std::string line;
    while (std::getline(std::cin, line)) {
      if (line.empty()) continue;
      std::vector<double> v;
      std::stringstream ss(line);
      for (std::string field; std::getline(ss, field, ',');) v.push_back(std::stod(field));
      const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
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
