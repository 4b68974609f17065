#include "gmi/interp/delaunay.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "gmi/core/error.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace gmi {

namespace {

// Reads what qhull wrote to its error stream (first line), for the hint of a gmi::Error.
std::string first_line(FILE* f) {
  if (!f) return {};
  std::rewind(f);
  char buf[512] = {0};
  if (!std::fgets(buf, sizeof buf, f)) return {};
  std::string s(buf);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// One run of qhull over the rows of u with `options` (qhull's command line), its memory freed when
// the run goes out of scope. qh() is the handle qhull's iteration macros read (as `qh`); message()
// the first line qhull wrote to its error stream when the run failed.
class QhullRun {
 public:
  QhullRun(const Eigen::Ref<const Eigen::MatrixXd>& u, std::string options)
      : points_(static_cast<std::size_t>(u.size())), err_(std::tmpfile()) {
    const int N = static_cast<int>(u.rows()), D = static_cast<int>(u.cols());
    for (int i = 0; i < N; ++i)
      for (int d = 0; d < D; ++d) points_[static_cast<std::size_t>(i) * D + d] = u(i, d);
    qh_zero(&qh_, err_);
    ok_ = qh_new_qhull(&qh_, D, N, points_.data(), False, options.data(), nullptr, err_) == 0;
    if (!ok_) message_ = first_line(err_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;
  ~QhullRun() {
    qh_freeqhull(&qh_, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
    if (err_) std::fclose(err_);
  }
  qhT* qh() { return &qh_; }
  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }

 private:
  std::vector<coordT> points_;  // qhull keeps a pointer to them
  FILE* err_;
  qhT qh_;
  bool ok_ = false;
  std::string message_;
};

double simplex_volume_factor(const Eigen::Ref<const Eigen::MatrixXd>& u, const int* idx, int D) {
  Eigen::MatrixXd e(D, D);
  for (int k = 0; k < D; ++k) e.col(k) = (u.row(idx[k + 1]) - u.row(idx[0])).transpose();
  return std::abs(e.determinant());
}

}  // namespace

std::vector<int> delaunay_simplices(const Eigen::Ref<const Eigen::MatrixXd>& u) {
  const int N = static_cast<int>(u.rows()), D = static_cast<int>(u.cols());
  if (D < 1 || N < D + 1)
    fail("blend-space", std::to_string(N) + " control vectors in " + std::to_string(D) +
                            " dimensions: a triangulation needs at least D + 1");
  std::vector<int> out;
  if (D == 1) {
    std::vector<int> order(static_cast<std::size_t>(N));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return u(a, 0) < u(b, 0); });
    for (int k = 0; k + 1 < N; ++k) {
      if (u(order[k + 1], 0) == u(order[k], 0)) continue;
      out.push_back(order[k]);
      out.push_back(order[k + 1]);
    }
    return out;
  }
  QhullRun run(u, "qhull d Qbb Qt Qz");
  if (run.ok()) {
    qhT* qh = run.qh();
    // Scale for the zero-volume test: the bounding box of the points.
    const double extent = (u.colwise().maxCoeff() - u.colwise().minCoeff()).maxCoeff();
    const double tiny = 1e-12 * std::pow(extent, D);
    facetT* facet;
    vertexT *vertex, **vertexp;
    FORALLfacets {
      if (facet->upperdelaunay) continue;
      std::vector<int> idx;
      FOREACHvertex_(facet->vertices) idx.push_back(qh_pointid(qh, vertex->point));
      if (static_cast<int>(idx.size()) != D + 1) continue;
      bool real = std::all_of(idx.begin(), idx.end(), [&](int i) { return i >= 0 && i < N; });
      if (!real || simplex_volume_factor(u, idx.data(), D) <= tiny) continue;
      out.insert(out.end(), idx.begin(), idx.end());
    }
  }
  if (!run.ok() || out.empty())
    fail("blend-space",
         "cannot triangulate the " + std::to_string(N) + " control vectors (do they span all " +
             std::to_string(D) + " axes?)",
         run.message().empty() ? "vary the samples along every control axis"
                                : "qhull: " + run.message());
  return out;
}

ConvexHull convex_hull(const Eigen::Ref<const Eigen::MatrixXd>& u) {
  const int N = static_cast<int>(u.rows()), D = static_cast<int>(u.cols());
  if (D < 1 || N < D + 1)
    fail("convex hull", std::to_string(N) + " control vectors in " + std::to_string(D) +
                            " dimensions: a hull needs at least D + 1");
  ConvexHull h;
  if (D == 1) {
    const double lo = u.col(0).minCoeff(), hi = u.col(0).maxCoeff();
    if (!(hi > lo)) fail("convex hull", "every control vector has the same value");
    h.normals.resize(2, 1);
    h.normals << 1, -1;
    h.offsets.resize(2);
    h.offsets << -hi, lo;
    return h;
  }
  QhullRun run(u, "qhull Qt");
  std::vector<double> rows, offsets;
  if (run.ok()) {
    qhT* qh = run.qh();
    facetT* facet;
    FORALLfacets {
      for (int d = 0; d < D; ++d) rows.push_back(facet->normal[d]);
      offsets.push_back(facet->offset);
    }
  }
  if (!run.ok() || offsets.empty())
    fail("convex hull",
         "cannot find the hull of the " + std::to_string(N) + " control vectors (do they span all " +
             std::to_string(D) + " axes?)",
         run.message().empty() ? "vary the samples along every control axis"
                                : "qhull: " + run.message());
  const Eigen::Index F = static_cast<Eigen::Index>(offsets.size());
  h.normals.resize(F, D);
  h.offsets.resize(F);
  for (Eigen::Index f = 0; f < F; ++f) {
    for (int d = 0; d < D; ++d) h.normals(f, d) = rows[static_cast<std::size_t>(f * D + d)];
    h.offsets[f] = offsets[static_cast<std::size_t>(f)];
  }
  return h;
}

double ConvexHull::outside(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  return (normals * q + offsets).maxCoeff();
}


}  // namespace gmi
