#include "gmi/align/dtw.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

#include "gmi/core/error.hpp"
#include "gmi/core/limits.hpp"

namespace gmi::align {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string cell(const Keyframe& k) {
  std::string s(1, '(');  // built by appends: GCC 12 warns falsely (-Wrestrict) on "(" + string
  s.append(std::to_string(k.first)).append(", ").append(std::to_string(k.second)).append(")");
  return s;
}

// Necessary condition for a path from a to b with runs of at most L: with d diagonal steps and
// runs of at most L between and around them, the longer side is at most d + L (d + 1).
bool segment_feasible(const Keyframe& a, const Keyframe& b, int L) {
  const long dr = b.first - a.first, ds = b.second - a.second;
  if (dr < 0 || ds < 0) return false;
  const long lo = std::min(dr, ds), hi = std::max(dr, ds);
  return hi - lo <= static_cast<long>(L) * (lo + 1);
}

}  // namespace

void DtwSettings::validate(int ref_frames, int sample_frames) const {
  if (max_run < 1 || max_run > limits::kMaxRun)
    fail("dtw", "max_run = " + std::to_string(max_run) + " is invalid",
         "use 1 to " + std::to_string(limits::kMaxRun) + " (default 3)");
  if (ref_frames < 1 || sample_frames < 1)
    fail("dtw", "empty cost matrix (" + std::to_string(ref_frames) + " x " +
                    std::to_string(sample_frames) + ")");
  // The predecessor table holds one byte per cell and state.
  const std::uint64_t bytes = static_cast<std::uint64_t>(ref_frames) *
                              static_cast<std::uint64_t>(sample_frames) *
                              static_cast<std::uint64_t>(2 * max_run + 1);
  if (bytes > limits::kMaxDtwBytes)
    fail("dtw",
         std::to_string(ref_frames) + " x " + std::to_string(sample_frames) +
             " frames with max_run " + std::to_string(max_run) + " need " +
             std::to_string(bytes >> 20) + " MiB of path table, more than gmi allows (" +
             std::to_string(limits::kMaxDtwBytes >> 20) + " MiB)",
         "cut the clips to shorter windows, resample them to a lower frame rate, or lower max_run");
  Keyframe prev{-1, -1};
  for (const Keyframe& k : keyframes) {
    if (k.first < 0 || k.first >= ref_frames || k.second < 0 || k.second >= sample_frames)
      fail("dtw", "keyframe " + cell(k) + " outside the " + std::to_string(ref_frames) + " x " +
                      std::to_string(sample_frames) + " frames");
    if (k.first <= prev.first || k.second <= prev.second)
      fail("dtw", "keyframe " + cell(k) + " does not follow " + cell(prev) + " in both frames",
           "keyframes must be strictly increasing in both clips");
    prev = k;
  }
}

namespace {

// Keyframes: the path runs from (0, 0) through every interior keyframe to (Tr - 1, Ts - 1); each
// segment between consecutive keyframes must be reachable with runs of at most L steps.
std::vector<Keyframe> path_keys(const DtwSettings& settings, int Tr, int Ts,
                                const std::string& where) {
  const int L = settings.max_run;
  std::vector<Keyframe> keys{{0, 0}};
  for (const Keyframe& k : settings.keyframes)
    if (k != Keyframe{0, 0} && k != Keyframe{Tr - 1, Ts - 1}) keys.push_back(k);
  keys.push_back({Tr - 1, Ts - 1});
  for (std::size_t n = 1; n < keys.size(); ++n)
    if (!segment_feasible(keys[n - 1], keys[n], L))
      fail(where,
           "no warp path from " + cell(keys[n - 1]) + " to " + cell(keys[n]) + " with at most " +
               std::to_string(L) + " consecutive steps in one direction",
           n == keys.size() - 1 && keys.size() == 2
               ? "the clips' lengths (" + std::to_string(Tr) + " and " + std::to_string(Ts) +
                     " frames) differ too much; cut them to comparable windows or raise max_run"
               : "drop or move that keyframe, or raise max_run");
  return keys;
}

// The cells a path through the keyframes may visit: row i's columns lo[i]..hi[i], and the
// diagonal steps it may not take. Interior keyframes only (the start and end cells are on every
// path). A monotone path passes (kr, ks) iff it visits no cell with i < kr, j > ks or with
// i > kr, j < ks, and takes neither diagonal step (kr-1, ks) -> (kr, ks+1) nor
// (kr, ks-1) -> (kr+1, ks), which jump past it.
struct Corridor {
  std::vector<int> lo, hi;
  std::vector<std::vector<int>> no_diagonal_into;

  Corridor(const std::vector<Keyframe>& keys, int Tr, int Ts)
      : lo(Tr, 0), hi(Tr, Ts - 1), no_diagonal_into(Tr) {
    for (std::size_t n = 1; n + 1 < keys.size(); ++n) {
      const auto [kr, ks] = keys[n];
      for (int i = 0; i < kr; ++i) hi[i] = std::min(hi[i], ks);
      for (int i = kr + 1; i < Tr; ++i) lo[i] = std::max(lo[i], ks);
      no_diagonal_into[kr].push_back(ks + 1);
      if (kr + 1 < Tr) no_diagonal_into[kr + 1].push_back(ks);
    }
  }
  bool diagonal_allowed(int i, int j) const {
    const auto& v = no_diagonal_into[i];
    return std::find(v.begin(), v.end(), j) == v.end();
  }
};

// The dynamic programme. States: 0 = arrived diagonally (or start), 1..L = r horizontal steps in
// a row, L+1..2L = r vertical steps in a row. Accumulated costs of the current and the previous
// row only; predecessors for every cell (one byte per state), so memory is Tr x Ts x (2L+1)
// bytes.
struct DtwTable {
  int Tr, Ts, L, S;
  std::vector<double> D;
  std::vector<std::int8_t> from;

  DtwTable(int tr, int ts, int l)
      : Tr(tr), Ts(ts), L(l), S(2 * l + 1),
        D(static_cast<std::size_t>(2) * ts * (2 * l + 1), kInf),
        from(static_cast<std::size_t>(tr) * ts * (2 * l + 1), -1) {}
  std::size_t at(int i, int j, int s) const {
    return (static_cast<std::size_t>(i) * Ts + j) * S + s;
  }
  std::size_t row(int i, int j, int s) const {
    return (static_cast<std::size_t>(i & 1) * Ts + j) * S + s;
  }

  // Cell (i, j) of cost c from its three neighbours (the diagonal one when allowed).
  void relax(int i, int j, double c, bool diagonal) {
    if (i > 0 && j > 0 && diagonal) {  // diagonal from any state
      double best = kInf;
      int arg = -1;
      for (int s = 0; s < S; ++s) {
        const double v = D[row(i - 1, j - 1, s)];
        if (v < best) best = v, arg = s;
      }
      if (arg >= 0) D[row(i, j, 0)] = best + c, from[at(i, j, 0)] = static_cast<std::int8_t>(arg);
    }
    if (i > 0) {  // horizontal: from (i-1, j)
      double best = D[row(i - 1, j, 0)];
      int arg = best < kInf ? 0 : -1;
      for (int s = L + 1; s < S; ++s) {
        const double v = D[row(i - 1, j, s)];
        if (v < best) best = v, arg = s;
      }
      if (arg >= 0) D[row(i, j, 1)] = best + c, from[at(i, j, 1)] = static_cast<std::int8_t>(arg);
      for (int r = 2; r <= L; ++r) {
        const double v = D[row(i - 1, j, r - 1)];
        if (v < kInf) D[row(i, j, r)] = v + c, from[at(i, j, r)] = static_cast<std::int8_t>(r - 1);
      }
    }
    if (j > 0) {  // vertical: from (i, j-1)
      double best = D[row(i, j - 1, 0)];
      int arg = best < kInf ? 0 : -1;
      for (int s = 1; s <= L; ++s) {
        const double v = D[row(i, j - 1, s)];
        if (v < best) best = v, arg = s;
      }
      if (arg >= 0)
        D[row(i, j, L + 1)] = best + c, from[at(i, j, L + 1)] = static_cast<std::int8_t>(arg);
      for (int r = 2; r <= L; ++r) {
        const double v = D[row(i, j - 1, L + r - 1)];
        if (v < kInf)
          D[row(i, j, L + r)] = v + c, from[at(i, j, L + r)] = static_cast<std::int8_t>(L + r - 1);
      }
    }
  }

  void fill(const Eigen::Ref<const Eigen::MatrixXd>& cost, const Corridor& corridor) {
    for (int i = 0; i < Tr; ++i) {
      std::fill(
          D.begin() + static_cast<std::ptrdiff_t>(row(i, 0, 0)),
          D.begin() + static_cast<std::ptrdiff_t>(row(i, 0, 0) + static_cast<std::size_t>(Ts) * S),
          kInf);
      for (int j = corridor.lo[i]; j <= corridor.hi[i]; ++j) {
        const double c = cost(i, j);
        if (i == 0 && j == 0) {
          D[row(0, 0, 0)] = c;
          continue;
        }
        relax(i, j, c, i > 0 && j > 0 && corridor.diagonal_allowed(i, j));
      }
    }
  }

  // The cheapest path ending in `state` at the last cell, from the predecessors.
  WarpPath path(int state, double cost) const {
    WarpPath out;
    out.cost = cost;
    int i = Tr - 1, j = Ts - 1;
    while (true) {
      out.cells.push_back({i, j});
      if (i == 0 && j == 0) break;
      const int prev = from[at(i, j, state)];
      assert(prev >= 0);
      if (state == 0)
        --i, --j;
      else if (state <= L)
        --i;
      else
        --j;
      state = prev;
    }
    std::reverse(out.cells.begin(), out.cells.end());
    return out;
  }
};

}  // namespace

WarpPath dtw(const Eigen::Ref<const Eigen::MatrixXd>& cost, const DtwSettings& settings,
             const std::string& where) {
  const int Tr = static_cast<int>(cost.rows()), Ts = static_cast<int>(cost.cols());
  settings.validate(Tr, Ts);
  const int L = settings.max_run;
  const Corridor corridor(path_keys(settings, Tr, Ts, where), Tr, Ts);
  DtwTable table(Tr, Ts, L);
  table.fill(cost, corridor);

  double best = kInf;
  int state = -1;
  for (int s = 0; s < table.S; ++s)
    if (table.D[table.row(Tr - 1, Ts - 1, s)] < best)
      best = table.D[table.row(Tr - 1, Ts - 1, s)], state = s;
  if (state < 0 || !std::isfinite(best))
    fail(where,
         "no warp path satisfies the constraints (" + std::to_string(Tr) + " x " +
             std::to_string(Ts) + " frames, max_run " + std::to_string(L) + ", " +
             std::to_string(settings.keyframes.size()) + " keyframes)",
         "check the cost matrix is finite, and the keyframes' spacing");
  return table.path(state, best);
}

bool check_path(const WarpPath& path, int ref_frames, int sample_frames,
                const DtwSettings& settings, std::string* why) {
  auto bad = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const auto& c = path.cells;
  if (c.empty()) return bad("empty path");
  if (c.front() != Keyframe{0, 0}) return bad("does not start at (0, 0) but at " + cell(c.front()));
  if (c.back() != Keyframe{ref_frames - 1, sample_frames - 1})
    return bad("does not end at " + cell({ref_frames - 1, sample_frames - 1}) + " but at " +
               cell(c.back()));
  int run_h = 0, run_v = 0;
  for (std::size_t n = 1; n < c.size(); ++n) {
    const int di = c[n].first - c[n - 1].first, dj = c[n].second - c[n - 1].second;
    if (di == 1 && dj == 1) {
      run_h = run_v = 0;
    } else if (di == 1 && dj == 0) {
      run_v = 0;
      if (++run_h > settings.max_run)
        return bad("more than " + std::to_string(settings.max_run) +
                   " horizontal steps in a row, ending at " + cell(c[n]));
    } else if (di == 0 && dj == 1) {
      run_h = 0;
      if (++run_v > settings.max_run)
        return bad("more than " + std::to_string(settings.max_run) +
                   " vertical steps in a row, ending at " + cell(c[n]));
    } else {
      return bad("invalid step from " + cell(c[n - 1]) + " to " + cell(c[n]));
    }
  }
  for (const Keyframe& k : settings.keyframes)
    if (std::find(c.begin(), c.end(), k) == c.end()) return bad("misses keyframe " + cell(k));
  return true;
}

Warp::Warp(std::vector<double> values) : values_(std::move(values)) {
  if (values_.size() < 2)
    fail("warp", "needs at least 2 reference frames, got " + std::to_string(values_.size()));
  for (std::size_t t = 1; t < values_.size(); ++t)
    if (!(values_[t] > values_[t - 1]))
      fail("warp", "not strictly increasing at frame " + std::to_string(t) + ": " +
                       shortest(values_[t - 1]) + " then " + shortest(values_[t]));
}

Warp Warp::from_path(const WarpPath& path, int ref_frames, int sample_frames,
                     const std::vector<Keyframe>& pinned) {
  if (ref_frames < 2 || sample_frames < 2)
    fail("warp", "clips need at least 2 frames each (" + std::to_string(ref_frames) + " and " +
                     std::to_string(sample_frames) + ")");
  for (const Keyframe& k : path.cells)
    if (k.first < 0 || k.first >= ref_frames || k.second < 0 || k.second >= sample_frames)
      fail("warp", "path cell " + cell(k) + " outside " + std::to_string(ref_frames) + " x " +
                       std::to_string(sample_frames));
  const int n = static_cast<int>(path.cells.size());
  if (n < 2 || path.cells.front() != Keyframe{0, 0} ||
      path.cells.back() != Keyframe{ref_frames - 1, sample_frames - 1})
    fail("warp", "path does not run from (0, 0) to the end cell");
  // Smooth the path's cells by a centred moving average along the path (5 cells, shrinking
  // symmetrically at the ends so both corners stay put). Both window ends move forward with k, so
  // the smoothed points stay monotone in both coordinates; a run of horizontal steps becomes a
  // shallow slope instead of a stall.
  // Path indices the average does not cross: the corners and the pinned cells.
  std::vector<int> stops{0};
  for (const Keyframe& key : pinned) {
    const auto it = std::find(path.cells.begin(), path.cells.end(), key);
    if (it == path.cells.end()) fail("warp", "pinned cell " + cell(key) + " is not on the path");
    stops.push_back(static_cast<int>(it - path.cells.begin()));
  }
  stops.push_back(n - 1);
  std::sort(stops.begin(), stops.end());
  std::vector<double> pi(n), pj(n), ci(n + 1, 0.0), cj(n + 1, 0.0);
  for (int k = 0; k < n; ++k) {
    ci[k + 1] = ci[k] + path.cells[k].first;
    cj[k + 1] = cj[k] + path.cells[k].second;
  }
  for (int k = 0; k < n; ++k) {
    const auto next = std::lower_bound(stops.begin(), stops.end(), k);  // first stop >= k
    const int after = *next, before = *next == k ? k : *(next - 1);
    const int h = std::min({2, k - before, after - k});
    pi[k] = (ci[k + h + 1] - ci[k - h]) / (2 * h + 1);
    pj[k] = (cj[k + h + 1] - cj[k - h]) / (2 * h + 1);
  }
  // A(t) on the smoothed polyline: the mean of its points exactly at t, else linear interpolation.
  std::vector<double> a(ref_frames);
  for (int t = 0; t < ref_frames; ++t) {
    const auto k1 = std::lower_bound(pi.begin(), pi.end(), static_cast<double>(t)) - pi.begin();
    const auto k2 = std::upper_bound(pi.begin(), pi.end(), static_cast<double>(t)) - pi.begin();
    if (k1 < k2) {
      double sj = 0;
      for (auto k = k1; k < k2; ++k) sj += pj[k];
      a[t] = sj / static_cast<double>(k2 - k1);
    } else {
      assert(k1 > 0 && k1 < n);
      const double u = (t - pi[k1 - 1]) / (pi[k1] - pi[k1 - 1]);
      a[t] = pj[k1 - 1] + u * (pj[k1] - pj[k1 - 1]);
    }
  }
  const double end = sample_frames - 1;
  const double eps = std::min(0.1, end / (ref_frames - 1) / 4.0);
  a.front() = 0.0;
  a.back() = end;
  // The minimum increment moves the frames beside the pinned ones, never the pinned ones.
  std::vector<char> fixed(static_cast<std::size_t>(ref_frames), 0);
  fixed.front() = fixed.back() = 1;
  for (const Keyframe& key : pinned) {
    a[key.first] = key.second;
    fixed[static_cast<std::size_t>(key.first)] = 1;
  }
  for (int t = 1; t < ref_frames - 1; ++t)
    if (!fixed[static_cast<std::size_t>(t)]) a[t] = std::max(a[t], a[t - 1] + eps);
  for (int t = ref_frames - 2; t >= 1; --t)
    if (!fixed[static_cast<std::size_t>(t)]) a[t] = std::min(a[t], a[t + 1] - eps);
  return Warp(std::move(a));
}

Warp Warp::uniform(int ref_frames, int sample_frames) {
  if (ref_frames < 2 || sample_frames < 2)
    fail("warp", "clips need at least 2 frames each (" + std::to_string(ref_frames) + " and " +
                     std::to_string(sample_frames) + ")");
  std::vector<double> a(ref_frames);
  const double slope = static_cast<double>(sample_frames - 1) / (ref_frames - 1);
  for (int t = 0; t < ref_frames; ++t) a[t] = t * slope;
  a.back() = sample_frames - 1;
  return Warp(std::move(a));
}

double Warp::operator()(double t) const {
  assert(!values_.empty());
  const double T = static_cast<double>(values_.size() - 1);
  t = std::clamp(t, 0.0, T);
  const std::size_t i = std::min(static_cast<std::size_t>(t), values_.size() - 2);
  const double u = t - static_cast<double>(i);
  return values_[i] + u * (values_[i + 1] - values_[i]);
}

double Warp::inverse(double s) const {
  assert(!values_.empty());
  s = std::clamp(s, values_.front(), values_.back());
  auto it = std::upper_bound(values_.begin(), values_.end(), s);
  std::size_t i = it == values_.begin() ? 0 : static_cast<std::size_t>(it - values_.begin()) - 1;
  i = std::min(i, values_.size() - 2);
  return static_cast<double>(i) + (s - values_[i]) / (values_[i + 1] - values_[i]);
}

std::vector<double> Warp::increments() const {
  std::vector<double> d(values_.size() - 1);
  for (std::size_t t = 1; t < values_.size(); ++t) d[t - 1] = values_[t] - values_[t - 1];
  return d;
}

double Warp::min_slope() const {
  const auto d = increments();
  return *std::min_element(d.begin(), d.end());
}

double Warp::max_slope() const {
  const auto d = increments();
  return *std::max_element(d.begin(), d.end());
}

}  // namespace gmi::align
