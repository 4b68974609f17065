// The native controller for the browser test's walk (web/tests/e2e.mjs): the page's walk mode
// (gmi::Steer in WebAssembly, web/wasm/binding.cpp's Walk) must give the same poses as
// gmi::Steer natively for the same inputs. Reads the page's log from stdin, one step per line:
//   start X Y HEADING FORWARD LEFT   (re)start at the floor point (X, Y) facing HEADING
//                         (radians), the first window for the axes (FORWARD, LEFT)
//   t DT X Y              advance DT seconds toward the floor point (X, Y)
//   h DT HEADING SPEED    advance under a heading (radians) and a speed (file units per second)
//   a DT FORWARD LEFT     advance under the model's axes
//   d V...                the declared axes' values (Steer::set_declared) from now on
// and writes one line per step: rho, the clamped flag (0/1), then every joint's global position
// (x y z per joint), all with 17 significant digits. The settings are the page's: the defaults,
// positions on.
//   gmi_steer_reference MODEL.gmi < log.txt
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "gmi/runtime/model.hpp"
#include "gmi/runtime/steer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gmi_steer_reference MODEL.gmi < log\n");
    return 2;
  }
  try {
    const auto model = gmi::Model::load(argv[1]);
    std::unique_ptr<gmi::Steer> steer;
    std::string line;
    int n = 0;
    while (std::getline(std::cin, line)) {
      ++n;
      if (line.empty()) continue;
      std::stringstream ss(line);
      std::string kind;
      if (line.rfind("d ", 0) == 0) {
        ss >> kind;
        std::vector<double> v;
        for (double x; ss >> x;) v.push_back(x);
        if (!steer) {
          std::fprintf(stderr, "gmi_steer_reference: stdin:%d: declared values before 'start'\n", n);
          return 1;
        }
        steer->set_declared(v);
        continue;
      }
      double a = 0, b = 0, c = 0, d = 0, e = 0;
      if (!(ss >> kind >> a >> b >> c) || (kind == "start" && !(ss >> d >> e))) {
        std::fprintf(stderr, "gmi_steer_reference: stdin:%d: expected a kind and its numbers\n", n);
        return 1;
      }
      if (kind == "start") {
        gmi::SteerSettings s;
        s.positions = true;
        s.start.floor = Eigen::Vector2d(a, b);
        s.start.heading = std::remainder(c, 2 * M_PI);
        if (!steer)
          steer = std::make_unique<gmi::Steer>(model, s, gmi::SteerControl::axes(d, e));
        else
          steer->reset(s.start, gmi::SteerControl::axes(d, e));
        continue;
      }
      if (!steer) {
        std::fprintf(stderr, "gmi_steer_reference: stdin:%d: a step before 'start'\n", n);
        return 1;
      }
      gmi::SteerControl control;
      if (kind == "t")
        control = gmi::SteerControl::target(b, c);
      else if (kind == "h")
        control = gmi::SteerControl::heading_speed(b, c);
      else if (kind == "a")
        control = gmi::SteerControl::axes(b, c);
      else {
        std::fprintf(stderr, "gmi_steer_reference: stdin:%d: unknown step '%s'\n", n, kind.c_str());
        return 1;
      }
      const gmi::SteerFrame& f = steer->advance(a, control);
      std::printf("%.17g %d", f.rho, f.clamped ? 1 : 0);
      for (int j = 0; j < f.joints; ++j)
        for (int k = 0; k < 3; ++k) std::printf(" %.17g", f.positions[j][k]);
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gmi_steer_reference: %s\n", e.what());
    return 1;
  }
  return 0;
}
