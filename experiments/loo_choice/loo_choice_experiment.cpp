// Experiment of issue 11 (not a timing benchmark): does the closed-form leave-one-out
// (BuildSettings::loo_method = ClosedForm; docs/method.md "Choosing p") choose what
// the fold-by-fold one chooses? For each family the per-pose model is built twice from the same
// aligned samples, once each way, with the settings gmi uses for it, and both score tables are
// printed with the wall time of the choice.
//   reach S: the demo's reaching family (16 clips, seed S), as `gmi demo` builds it (anisotropy on:
//            axis factor and p) and isotropic (p alone); S x N (e.g. 1x69): N clips
//   reach-iso S: the same, isotropic only
//   carry S: the carrying family (40 clips, seed S): pose trend "auto" and p
//   manifest PATH: any manifest (e.g. the walks of `gmi demo --walk`), its own settings
//   build/release/experiments/loo_choice/gmi_experiment_loo_choice reach 1 reach 2 reach 3 carry 1
//       manifest /tmp/walk/walk.toml   (one command line)

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gmi/gen/carry.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "reach_family.hpp"

namespace fs = std::filesystem;

namespace {

const char* trend_name(gmi::PoseTrend t) {
  return t == gmi::PoseTrend::Constant ? "constant" : "two-step";
}

std::string factors(const std::vector<double>& f) {
  std::string s;
  for (double x : f) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%.3g", s.empty() ? "" : ",", x);
    s += b;
  }
  return s;
}

struct Run {
  gmi::BuildReport report;
  double seconds = 0;
};

Run build(const gmi::SampleSet& samples, gmi::BuildSettings bs, bool folds) {
  gmi::SilentProgress quiet;
  bs.loo_method = folds ? gmi::LooMethod::FoldByFold : gmi::LooMethod::ClosedForm;
  Run r;
  const auto t0 = std::chrono::steady_clock::now();
  gmi::build_model(samples, bs, quiet, &r.report);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void compare(const std::string& title, const gmi::SampleSet& samples, const gmi::BuildSettings& bs) {
  const Run cf = build(samples, bs, false), fb = build(samples, bs, true);
  std::printf("\n## %s (N = %d, T = %d)\n\n", title.c_str(), samples.size(), samples.frames());
  const bool same = cf.report.shape == fb.report.shape &&
                    cf.report.axis_factors == fb.report.axis_factors &&
                    cf.report.pose_trend == fb.report.pose_trend;
  std::printf("| | closed form | fold by fold |\n|---|---|---|\n");
  std::printf("| chosen p | %s | %s |\n", cf.report.shape.name().c_str(),
              fb.report.shape.name().c_str());
  std::printf("| axis factors | %s | %s |\n", factors(cf.report.axis_factors).c_str(),
              factors(fb.report.axis_factors).c_str());
  std::printf("| pose trend | %s | %s |\n", trend_name(cf.report.pose_trend),
              trend_name(fb.report.pose_trend));
  std::printf("| criterion | %s | %s |\n", cf.report.p_criterion.c_str(),
              fb.report.p_criterion.c_str());
  std::printf("| leave-one-out s (wall) | %.3f | %.3f |\n", cf.report.loo_seconds,
              fb.report.loo_seconds);
  std::printf("| build s (wall) | %.3f | %.3f |\n", cf.seconds, fb.seconds);
  std::printf("same choice: %s\n", same ? "yes" : "NO");
  if (!cf.report.p_scores.empty() && cf.report.p_scores.size() == fb.report.p_scores.size()) {
    std::printf("\n| p | closed form | fold by fold |\n|---|---|---|\n");
    for (std::size_t k = 0; k < cf.report.p_scores.size(); ++k)
      std::printf("| %s | %.4f | %.4f |\n", cf.report.p_scores[k].first.name().c_str(),
                  cf.report.p_scores[k].second, fb.report.p_scores[k].second);
  }
  if (!cf.report.trend_scores.empty() &&
      cf.report.trend_scores.size() == fb.report.trend_scores.size()) {
    std::printf("\n| trend, p | closed form | fold by fold |\n|---|---|---|\n");
    for (std::size_t k = 0; k < cf.report.trend_scores.size(); ++k)
      std::printf("| %s, %s | %.4f | %.4f |\n", trend_name(std::get<0>(cf.report.trend_scores[k])),
                  std::get<1>(cf.report.trend_scores[k]).name().c_str(),
                  std::get<2>(cf.report.trend_scores[k]), std::get<2>(fb.report.trend_scores[k]));
  }
  if (!cf.report.anisotropy_scores.empty() &&
      cf.report.anisotropy_scores.size() == fb.report.anisotropy_scores.size()) {
    // One row per factor, one column per shape, closed / fold.
    std::printf("\n| factors | p: closed form / fold by fold ... |\n|---|---|\n");
    const auto& a = cf.report.anisotropy_scores;
    const auto& b = fb.report.anisotropy_scores;
    for (std::size_t k = 0; k < a.size();) {
      std::string row = "| " + factors(std::get<0>(a[k])) + " |";
      const std::vector<double> f = std::get<0>(a[k]);
      for (; k < a.size() && std::get<0>(a[k]) == f; ++k) {
        char c[96];
        std::snprintf(c, sizeof c, " %s %.3f / %.3f", std::get<1>(a[k]).name().c_str(),
                      std::get<2>(a[k]), std::get<2>(b[k]));
        row += c;
      }
      std::printf("%s |\n", row.c_str());
    }
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path dir = fs::temp_directory_path() / "gmi-loo-choice";
  gmi::SilentProgress quiet;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string kind = argv[a], arg = argv[a + 1];
    if (kind == "reach" || kind == "reach-iso") {
      // S, or SxN for N clips (reach-iso: the isotropic build only).
      gmi::gen::ReachSettings rs;
      rs.seed = std::stoul(arg);
      if (const auto x = arg.find('x'); x != std::string::npos) rs.samples = std::stoi(arg.substr(x + 1));
      const gmi::SampleSet samples = gmi::bench::reach_family_samples(dir / ("reach-" + arg), rs);
      gmi::BuildSettings bs = gmi::BuildSettings::from(samples.manifest);
      bs.anisotropy = true;
      if (kind == "reach") compare("reach seed " + arg + ", anisotropic (gmi demo)", samples, bs);
      bs.anisotropy = false;
      compare("reach seed " + arg + ", isotropic", samples, bs);
    } else if (kind == "carry") {
      gmi::gen::CarrySettings cs;
      cs.seed = std::stoul(arg);
      const auto family = gmi::gen::write_carry_family(dir / ("carry-" + arg), cs);
      const gmi::Manifest manifest = gmi::load_manifest(family.manifest);
      const gmi::SampleSet samples = gmi::prepare_samples(manifest, quiet);
      compare("carry seed " + arg + " (manifest settings)", samples,
              gmi::BuildSettings::from(manifest));
    } else if (kind == "manifest") {
      const gmi::Manifest manifest = gmi::load_manifest(arg);
      const gmi::SampleSet samples = gmi::prepare_samples(manifest, quiet);
      compare(arg, samples, gmi::BuildSettings::from(manifest));
    } else {
      std::fprintf(stderr, "unknown family '%s' (reach S, carry S, manifest PATH)\n",
                   kind.c_str());
      return 2;
    }
  }
  return 0;
}
