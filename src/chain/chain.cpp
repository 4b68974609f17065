#include "gmi/chain/chain.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/align/foot_lock.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/metrics/foot_sliding.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/plot/plot.hpp"

namespace gmi::chain {

namespace {

std::string trim(std::string s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// Six significant digits ("1e+300", "230"): numbers in messages.
std::string short_number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

bool parse_number(const std::string& text, double& out) {
  const std::string t = trim(text);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(out);
}

}  // namespace

Path parse_path(const std::string& text, const std::string& source) {
  Path path;
  // A UTF-8 byte order mark (spreadsheets write one) is skipped.
  std::istringstream in(text.starts_with("\xEF\xBB\xBF") ? text.substr(3) : text);
  std::string line;
  int number = 0;
  bool header = false;
  std::string second = "left";  // the header's second name (left, z or y)
  while (std::getline(in, line)) {
    ++number;
    const std::string where = source + ":" + std::to_string(number);
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    for (std::size_t from = 0;;) {
      const auto comma = line.find(',', from);
      fields.push_back(trim(line.substr(from, comma == std::string::npos ? comma : comma - from)));
      if (comma == std::string::npos) break;
      from = comma + 1;
    }
    const std::size_t want = 2 + path.declared.size();
    if (fields.size() < 2 || (header && fields.size() != want))
      fail(where,
           want == 2 ? "expected two comma-separated fields, got '" + printable(line) + "'"
                     : "expected " + std::to_string(want) +
                           " comma-separated fields (as the header), got '" + printable(line) + "'",
           "rows are 'forward,left' displacements or 'x,z' floor points, then the values of the "
           "header's declared axes");
    const std::string a = fields[0], b = fields[1];
    if (!header) {
      if (a == "forward" && b == "left")
        path.kind = Path::Kind::Displacements;
      else if (a == "x" && (b == "z" || b == "y"))
        path.kind = Path::Kind::Polyline;
      else
        fail(where, "unknown header '" + printable(line) + "'",
             "the first line is 'forward,left' (two-stride displacements) or 'x,z' / 'x,y' (a "
             "floor polyline), then any declared axes of the model (e.g. forward,left,energy)");
      for (std::size_t k = 2; k < fields.size(); ++k) {
        if (fields[k].empty() || std::find(fields.begin(), fields.begin() + static_cast<long>(k),
                                           fields[k]) != fields.begin() + static_cast<long>(k))
          fail(where, "header column " + std::to_string(k + 1) + " '" + printable(fields[k]) +
                          "' must name a declared axis once");
        path.declared.push_back(fields[k]);
      }
      second = b;
      header = true;
      continue;
    }
    Eigen::Vector2d row;
    if (!parse_number(a, row[0]) || !parse_number(b, row[1]))
      fail(where, "expected two finite numbers, got '" + printable(line) + "'");
    Eigen::VectorXd values(static_cast<Eigen::Index>(path.declared.size()));
    for (std::size_t k = 0; k < path.declared.size(); ++k)
      if (!parse_number(fields[2 + k], values[static_cast<Eigen::Index>(k)]))
        fail(where, "'" + path.declared[k] + "' must be a finite number, got '" +
                        printable(fields[2 + k]) + "'");
    const bool disp = path.kind == Path::Kind::Displacements;
    for (int k = 0; k < 2; ++k)
      if (!(std::abs(row[k]) <= kMaxPathCoordinate))
        fail(where,
             "'" + (k == 0 ? std::string(disp ? "forward" : "x") : second) +
                 "' = " + short_number(row[k]) + " is beyond +-1e9, the largest " +
                 (disp ? "displacement" : "floor coordinate") + " a chain walks",
             "give the path in its model's units");
    path.rows.push_back(row);
    path.values.push_back(values);
  }
  if (!header) fail(source, "no header line", "start with 'forward,left' or 'x,z'");
  if (path.rows.empty()) fail(source, "the path has no rows");
  path.source = source;
  return path;
}

Path load_path(const std::filesystem::path& file) {
  return parse_path(read_file(file), file.string());
}

namespace {

// Floor geometry of one up axis: floor coordinates <-> 3D, headings of floor directions.
struct Floor {
  UpAxis axis;
  Vec3 up, fwd, left;
  explicit Floor(UpAxis a)
      : axis(a), up(up_vector(a)), fwd(forward_vector(a)), left(up.cross(forward_vector(a))) {}
  Eigen::Vector2d of(const Vec3& p) const {
    return axis == UpAxis::Y ? Eigen::Vector2d(p.x(), p.z()) : Eigen::Vector2d(p.x(), p.y());
  }
  Vec3 to3(const Eigen::Vector2d& f) const {
    return axis == UpAxis::Y ? Vec3(f[0], 0, f[1]) : Vec3(f[0], f[1], 0);
  }
  // Heading (radians) that turns the forward axis onto floor direction d.
  double heading(const Eigen::Vector2d& d) const {
    const Vec3 v = to3(d);
    return std::atan2(v.dot(left), v.dot(fwd));
  }
  // Floor vector of (forward, left) in a frame of heading h.
  Eigen::Vector2d world(double h, const Eigen::Vector2d& local) const {
    const Quat q = yaw_rotation(h, up);
    return of(local[0] * (q * fwd) + local[1] * (q * left));
  }
  // (forward, left) of floor vector d in a frame of heading h.
  Eigen::Vector2d local(double h, const Eigen::Vector2d& d) const {
    const Quat q = yaw_rotation(h, up);
    const Vec3 v = to3(d);
    return {v.dot(q * fwd), v.dot(q * left)};
  }
};

// A polyline with its cumulative arc length.
struct Polyline {
  std::vector<Eigen::Vector2d> p;
  std::vector<double> s;  // arc length at each point
  explicit Polyline(const std::vector<Eigen::Vector2d>& points) {
    for (const auto& q : points)
      if (p.empty() || (q - p.back()).norm() > 1e-9) p.push_back(q);
    s.assign(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  }
  double length() const { return s.empty() ? 0 : s.back(); }
  Eigen::Vector2d at(double a) const {
    if (p.size() == 1 || a <= 0) return p.front();
    if (a >= length()) return p.back();
    const auto i = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), a) - s.begin());
    const double w = (a - s[i - 1]) / (s[i] - s[i - 1]);
    return (1 - w) * p[i - 1] + w * p[i];
  }
  // Arc length of the point nearest q among arc lengths [lo, hi].
  double project(const Eigen::Vector2d& q, double lo, double hi) const {
    double best = lo, best_d = INFINITY;
    for (std::size_t i = 1; i < p.size(); ++i) {
      if (s[i] < lo || s[i - 1] > hi) continue;
      const Eigen::Vector2d e = p[i] - p[i - 1];
      double w = std::clamp((q - p[i - 1]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      double a = std::clamp(s[i - 1] + w * (s[i] - s[i - 1]), lo, hi);
      const double d = (at(a) - q).norm();
      if (d < best_d) best_d = d, best = a;
    }
    return best;
  }
  double distance(const Eigen::Vector2d& q) const {
    if (p.size() == 1) return (q - p[0]).norm();
    double best = INFINITY;
    for (std::size_t i = 1; i < p.size(); ++i) {
      const Eigen::Vector2d e = p[i] - p[i - 1];
      const double w = std::clamp((q - p[i - 1]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p[i - 1] + w * e - q).norm());
    }
    return best;
  }
};

// One pose of a motion at fractional frame t, with its body root's global transform.
struct Pose {
  std::vector<Vec3> lt, gp;
  std::vector<Quat> lr, gr;
  void at(const Motion& m, double t) {
    const auto J = static_cast<std::size_t>(m.joints());
    lt.resize(J), lr.resize(J), gp.resize(J), gr.resize(J);
    sample_pose(m, t, lt.data(), lr.data());
    forward_kinematics(*m.skeleton, lt.data(), lr.data(), gp.data(), gr.data());
  }
};

// The control frame of a segment's last stride: the body root's floor position at frame `from`
// and the direction of its floor travel from there to the last frame (the body root's heading
// there when it hardly moves).
align::FloorPlacement last_stride_frame(const Motion& m, int body_root, double from,
                                        const Floor& floor) {
  Pose a, b;
  a.at(m, from);
  b.at(m, m.frames - 1);
  const Vec3 pa = a.gp[static_cast<std::size_t>(body_root)];
  const Vec3 pb = b.gp[static_cast<std::size_t>(body_root)];
  align::FloorPlacement f;
  f.floor = floor.of(pa);
  const Eigen::Vector2d d = floor.of(pb) - f.floor;
  const double height = pa.dot(floor.up);
  if (d.norm() > align::kMinTravel * std::abs(height))
    f.heading = floor.heading(d);
  else
    f.heading = align::heading_of(a.gr[static_cast<std::size_t>(body_root)], floor.up);
  return f;
}

// The planned path of a displacement list (arc geometry, docs/chain.md): each segment's K
// strides on a circular arc whose window displacement is the control, the first stride's chord
// being the frame's forward axis; the next frame at the start of the last stride.
// `ends` receives every segment's planned window end: its planned frame plus its control.
std::vector<Eigen::Vector2d> planned_path(const std::vector<Eigen::Vector2d>& controls, int K,
                                          align::FloorPlacement g, const Floor& floor,
                                          std::vector<Eigen::Vector2d>* ends) {
  std::vector<Eigen::Vector2d> pts{g.floor};
  for (std::size_t k = 0; k < controls.size(); ++k) {
    const Eigen::Vector2d& d = controls[k];
    if (ends) ends->push_back(g.floor + floor.world(g.heading, d));
    const double psi = std::atan2(d[1], d[0]);
    const double tau = 2 * psi / (K - 1);  // turn per stride
    Eigen::Vector2d sum(0, 0);
    for (int j = 0; j < K; ++j) sum += Eigen::Vector2d(std::cos(j * tau), std::sin(j * tau));
    const double chord = d.norm() / std::max(1e-12, sum.norm());
    const bool last = k + 1 == controls.size();
    Eigen::Vector2d local(0, 0);
    for (int j = 0; j < (last ? K : K - 1); ++j) {
      local += chord * Eigen::Vector2d(std::cos(j * tau), std::sin(j * tau));
      pts.push_back(g.floor + floor.world(g.heading, local));
    }
    if (!last) {
      g.floor = pts.back();
      g.heading += (K - 1) * tau;
    }
  }
  return pts;
}

void check_chain_model(const Model& m) {
  const int K = m.extractor().gait_strides;
  if (K < 2 || m.dimension() < 2)
    fail("chain", "model '" + m.name() + "' is not a gait model of two-stride windows",
         "chain a model built with [alignment] gait = true, strides >= 2 and two control axes "
         "(forward, left)");
  if (m.extractor().kind != ExtractorKind::RootDisplacement)
    fail("chain", "model '" + m.name() + "' is not controlled by its root displacement",
         "chain a walk model with extractor = \"root-displacement\"");
}

// The path's declared values (the model's axes after forward and left, a style), checked against
// the model: one (possibly empty) vector per row (a path built in code may leave them out when
// the model has none).
std::vector<Eigen::VectorXd> declared_values(const Model& m, const Path& path) {
  const int extra = m.dimension() - 2;
  const std::string where = path.source.empty() ? std::string("chain") : path.source;
  std::string names;
  for (int d = 2; d < m.dimension(); ++d) names += (names.empty() ? "" : ",") + m.axes()[d];
  if (static_cast<int>(path.declared.size()) != extra)
    fail(where,
         "the path gives " + std::to_string(path.declared.size()) +
             " declared value(s) per row, model '" + m.name() + "' has " + std::to_string(extra) +
             " declared axis/axes" + (extra ? " (" + names + ")" : std::string()),
         extra ? "add the columns to the header: forward,left," + names + " (or x,z," + names + ")"
               : std::string("a path of two columns"));
  for (int d = 0; d < extra; ++d)
    if (path.declared[static_cast<std::size_t>(d)] != m.axes()[static_cast<std::size_t>(2 + d)])
      fail(where,
           "header column " + std::to_string(d + 3) + " '" +
               path.declared[static_cast<std::size_t>(d)] + "' is not the model's axis '" +
               m.axes()[static_cast<std::size_t>(2 + d)] + "'",
           "name the model's declared axes in order: " + names);
  if (!(path.values.size() == path.rows.size() || (extra == 0 && path.values.empty())))
    fail(where, "the path's declared values are not one per row");
  std::vector<Eigen::VectorXd> values = path.values;
  if (values.empty()) values.assign(path.rows.size(), Eigen::VectorXd());
  return values;
}

// The samples' two-stride distances: the scale of a segment.
struct SampleDistances {
  double mean = 0, min = INFINITY;
};

SampleDistances sample_distances(const Model& m) {
  SampleDistances out;
  for (int i = 0; i < m.samples(); ++i) {
    const double d = m.controls().row(i).head<2>().norm();
    out.mean += d / m.samples();
    out.min = std::min(out.min, d);
  }
  return out;
}

// What the path asks for, checked before anything is synthesized (a path 0,0 -> 0,1e9 or a
// million rows ran 30 s and exhausted 8 GB before "out of memory"): its rows and start within
// kMaxPathCoordinate, and the frames of the walk and of its segments (kept for the report)
// within the Limits. A segment has about the model's T aligned frames; the walk (K - 1) n + 1
// strides of (T - 1) / K frames. Returns the number of segments the path needs.
double checked_segments(const Model& m, const Path& path, const ChainSettings& settings,
                        double mean_d) {
  const int K = m.extractor().gait_strides;
  const std::string where = path.source.empty() ? std::string("chain") : path.source;
  for (std::size_t k = 0; k < path.rows.size(); ++k)
    if (!(path.rows[k].cwiseAbs().maxCoeff() <= kMaxPathCoordinate))
      fail(where, "row " + std::to_string(k + 1) + " holds " +
                      short_number(path.rows[k].cwiseAbs().maxCoeff()) +
                      ", beyond +-1e9, the largest number a chain walks");
  if (!(settings.start.floor.size() == 0 ||
        settings.start.floor.cwiseAbs().maxCoeff() <= kMaxPathCoordinate) ||
      !std::isfinite(settings.start.heading))
    fail("chain start", "beyond +-1e9 or not finite");
  double segments_needed = static_cast<double>(path.rows.size());
  if (path.kind == Path::Kind::Polyline) {
    segments_needed = settings.segments;
    if (settings.segments == 0)
      segments_needed =
          std::max(1.0, std::round((Polyline(path.rows).length() / (mean_d / K) - 1) / (K - 1)));
  }
  const double T = m.frames(), J = m.skeleton()->size();
  const double walk = ((K - 1) * segments_needed + 1) * (T - 1) / K + 1;
  const double held = walk + segments_needed * T;
  if (!(held <= static_cast<double>(limits::kMaxFrames)) ||
      !(held * J <= static_cast<double>(limits::kMaxJointFrames)))
    fail(where,
         "the path needs " + short_number(segments_needed) + " two-stride segments, a walk of " +
             short_number(walk) + " frames (" + short_number(held) + " with its segments) of " +
             short_number(J) + " joints: more than gmi holds in memory",
         "at most " + std::to_string(limits::kMaxJointFrames) +
             " joint poses (frames x joints) and " + std::to_string(limits::kMaxFrames) +
             " frames (README, Limits): walk a shorter path or fewer segments");
  return segments_needed;
}

// Synthesizes the chain's segments one after the other into out.segments, out.segment_motions
// and out.warnings.
struct SegmentMaker {
  const Model& m;
  const ChainSettings& settings;
  const Floor& floor;
  int K, body_root;
  SynthesisWorkspace& ws;  // one synthesis job per segment, one workspace for all of them
  ChainResult& out;
  SynthesisSettings job{};
  SynthesisResult segment{};

  // The samples' bounds widened, axis by axis, to include what the path itself asks: a
  // closed-loop correction stays inside them.
  Eigen::Vector2d keep_in_bounds(const Eigen::Vector2d& c, const Eigen::Vector2d& asked,
                                 bool& cut) const {
    Eigen::Vector2d kept = c;
    for (int d = 0; d < 2; ++d) {
      const double lo = std::min(m.lower()[d], asked[d]), hi = std::max(m.upper()[d], asked[d]);
      kept[d] = std::clamp(c[d], lo, hi);
    }
    cut = (kept - c).norm() > 1e-9;
    return kept;
  }

  // declared: the values of the model's declared axes (a style) for this segment.
  void add(const Eigen::Vector2d& c, const Eigen::Vector2d& asked, bool cut,
           const Eigen::Vector2d& target, const align::FloorPlacement& start,
           const Eigen::VectorXd& declared) {
    SegmentReport r;
    r.control.resize(2 + declared.size());
    r.control << c, declared;
    r.path_control.resize(2 + declared.size());
    r.path_control << asked, declared;
    r.clamped = cut;
    r.target = target;
    r.start = start;
    r.excess = m.check_control(r.control);
    r.extrapolated = r.excess > settings.margin;
    const int index = static_cast<int>(out.segments.size());
    if (r.extrapolated) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "segment %d (forward %.1f, left %.1f) is outside the samples' bounds by %.0f%% "
                    "of an axis's range",
                    index + 1, c[0], c[1], 100 * r.excess);
      if (settings.strict)
        fail("chain", buf, "follow a gentler path, or drop --strict to extrapolate");
      out.warnings.push_back(buf);
    }
    job.start = start;
    synthesize(m, r.control, job, ws, segment);
    out.segment_motions.push_back(std::move(segment.motion));
    const Motion& seg = out.segment_motions.back();
    r.rho = segment.rho;
    r.frames = seg.frames;
    r.achieved = extract_control(seg, m.extractor(), body_root, "segment");
    Pose e;
    e.at(seg, seg.frames - 1);
    r.end = floor.of(e.gp[static_cast<std::size_t>(body_root)]);
    out.segments.push_back(r);
  }

  // Where the next segment starts: the last one's last stride.
  align::FloorPlacement next_frame() const {
    const Motion& last = out.segment_motions.back();
    const double L = last.frames - 1;
    return last_stride_frame(last, body_root, L - L / K, floor);
  }
};

void walk_displacements(SegmentMaker& seg, const Path& path,
                        const std::vector<Eigen::VectorXd>& values) {
  std::vector<Eigen::Vector2d> ends;
  seg.out.requested = planned_path(path.rows, seg.K, seg.settings.start, seg.floor, &ends);
  align::FloorPlacement f = seg.settings.start;
  for (std::size_t k = 0; k < path.rows.size(); ++k) {
    const Eigen::Vector2d& row = path.rows[k];
    if (k == 0 || !seg.settings.closed_loop) {  // the first segment starts on the plan
      if (k > 0) f = seg.next_frame();
      seg.add(row, row, false, k == 0 ? ends[k] : f.floor + seg.floor.world(f.heading, row), f,
              values[k]);
      continue;
    }
    // Closed loop: from where the chain is, the displacement to the planned window end.
    f = seg.next_frame();
    bool cut = false;
    const Eigen::Vector2d c =
        seg.keep_in_bounds(seg.floor.local(f.heading, ends[k] - f.floor), row, cut);
    seg.add(c, row, cut, ends[k], f, values[k]);
  }
}

// The declared values at arc length a of the path as given (its points, repeats included),
// interpolated linearly between its rows.
Eigen::VectorXd values_at(const Path& path, const std::vector<Eigen::VectorXd>& values, double a) {
  if (values.front().size() == 0 || a <= 0) return values.front();
  double arc = 0;
  for (std::size_t i = 1; i < path.rows.size(); ++i) {
    const double step = (path.rows[i] - path.rows[i - 1]).norm();
    if (a <= arc + step && step > 0) {
      const double w = (a - arc) / step;
      return (1 - w) * values[i - 1] + w * values[i];
    }
    arc += step;
  }
  return values.back();
}

void walk_polyline(SegmentMaker& seg, const Path& path, const std::vector<Eigen::VectorXd>& values,
                   double segments_needed, double min_d) {
  const int K = seg.K;
  const Polyline line(path.rows);
  if (line.p.size() < 2)
    fail("chain",
         "the path has fewer than two distinct points: it cannot be cut into "
         "two-stride targets");
  const double length = line.length();
  const int n = static_cast<int>(segments_needed);  // bounded by checked_segments
  const double stride = length / ((K - 1) * n + 1);
  if (K * stride < 0.5 * min_d) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "the path (%.1f long) cannot be cut into %d two-stride targets: each would be "
                  "%.1f long, under half the shortest sample displacement (%.1f)",
                  length, n, K * stride, min_d);
    fail("chain", buf,
         n > 1 ? "use fewer segments or a longer path" : "give a path at least that long");
  }
  align::FloorPlacement f;
  f.floor = line.at(0);
  f.heading = seg.floor.heading(line.at(stride) - f.floor);
  double a = 0;
  for (int k = 0; k < n; ++k) {
    if (k > 0) {
      f = seg.next_frame();
      a = line.project(f.floor, a, a + 3 * K * stride);
    }
    const int remaining = (n - k) * (K - 1) + 1;  // strides still to walk
    const double target = std::min(length, a + K * (length - a) / remaining);
    const Eigen::Vector2d c = seg.floor.local(f.heading, line.at(target) - f.floor);
    seg.add(c, c, false, line.at(target), f, values_at(path, values, target));
  }
  seg.out.requested = line.p;
}

// The chained motion's poses, appended frame by frame: a segment's pose, or two segments' blended
// with weight w. Joints above the body root keep segment 0's frame-0 transforms; the body root is
// set in their frame from its global transform.
class ChainedPoses {
 public:
  ChainedPoses(const std::vector<Motion>& segments, const Model& m)
      : segments_(segments), J_(static_cast<std::size_t>(m.skeleton()->size())),
        br_(static_cast<std::size_t>(m.body_root())), above_(J_, false) {
    ancestors_.at(segments.front(), 0);
    const int parent = m.skeleton()->parent(m.body_root());
    parent_r_ = parent >= 0 ? ancestors_.gr[static_cast<std::size_t>(parent)] : Quat::Identity();
    parent_t_ = parent >= 0 ? ancestors_.gp[static_cast<std::size_t>(parent)] : Vec3(0, 0, 0);
    for (int j = parent; j >= 0; j = m.skeleton()->parent(j))
      above_[static_cast<std::size_t>(j)] = true;
  }

  // Segment ka at time ta, blended with segment kb at tb by w when kb >= 0.
  void emit(int ka, double ta, int kb, double tb, double w) {
    a_.at(segments_[static_cast<std::size_t>(ka)], ta);
    if (kb >= 0) b_.at(segments_[static_cast<std::size_t>(kb)], tb);
    Vec3 gp = a_.gp[br_];
    Quat gr = a_.gr[br_];
    if (kb >= 0) {
      gp = (1 - w) * a_.gp[br_] + w * b_.gp[br_];
      gr = slerp(a_.gr[br_], b_.gr[br_], w);
    }
    for (std::size_t j = 0; j < J_; ++j) {
      if (above_[j]) {
        lts.push_back(ancestors_.lt[j]);
        lrs.push_back(ancestors_.lr[j]);
      } else if (j == br_) {
        lts.push_back(parent_r_.conjugate() * (gp - parent_t_));
        lrs.push_back((parent_r_.conjugate() * gr).normalized());
      } else if (kb >= 0) {
        lts.push_back((1 - w) * a_.lt[j] + w * b_.lt[j]);
        lrs.push_back(slerp(a_.lr[j], b_.lr[j], w));
      } else {
        lts.push_back(a_.lt[j]);
        lrs.push_back(a_.lr[j]);
      }
    }
    ++count;
  }

  std::vector<Vec3> lts;
  std::vector<Quat> lrs;
  int count = 0;

 private:
  const std::vector<Motion>& segments_;
  std::size_t J_, br_;
  std::vector<bool> above_;
  Pose ancestors_, a_, b_;
  Quat parent_r_;
  Vec3 parent_t_;
};

// The chained timeline (chain.hpp): pure frames of a segment at rate 1, one blend per overlap.
// Writes out.motion and out.joins.
void join_segments(ChainResult& out, const Model& m, int K) {
  const int N = static_cast<int>(out.segment_motions.size());
  ChainedPoses poses(out.segment_motions, m);
  auto frames_of = [&](int k) { return out.segment_motions[static_cast<std::size_t>(k)].frames; };
  int k = 0;
  double t = 0;  // time in segment k, its frames
  for (;;) {
    const double L = frames_of(k) - 1;
    const double P = L / K;
    if (k == N - 1) {
      for (; t <= L - 0.5; t += 1) poses.emit(k, t, -1, 0, 0);
      poses.emit(k, L, -1, 0, 0);
      break;
    }
    const double e = L - P;  // start of the last stride
    for (; t < e; t += 1) poses.emit(k, t, -1, 0, 0);
    const double Pn = static_cast<double>(frames_of(k + 1) - 1) / K;
    double phase = (t - e) / P;
    const int join_first = poses.count;
    while (phase < 1) {
      const double w = phase * phase * (3 - 2 * phase);
      poses.emit(k, e + phase * P, k + 1, phase * Pn, w);
      phase += (1 - w) / P + w / Pn;
    }
    out.joins.emplace_back(join_first, poses.count);
    t = Pn + (phase - 1) * Pn;
    ++k;
  }
  check_motion_size("chain", poses.count, m.skeleton()->size());
  out.motion = Motion::rest(m.skeleton(), poses.count, m.frame_time());
  out.motion.translations = std::move(poses.lts);
  out.motion.rotations = std::move(poses.lrs);
}

}  // namespace

ChainResult chain_walk(std::shared_ptr<const Model> model, const Path& path,
                       const ChainSettings& settings) {
  const Model& m = *model;
  check_chain_model(m);
  const std::vector<Eigen::VectorXd> values = declared_values(m, path);
  const int K = m.extractor().gait_strides;
  if (settings.segments < 0) fail("chain", "the number of segments is negative");
  const Floor floor(m.skeleton()->up());
  SynthesisWorkspace ws(m);

  ChainResult out;
  const SampleDistances dist = sample_distances(m);
  const double segments_needed = checked_segments(m, path, settings, dist.mean);
  SegmentMaker seg{m, settings, floor, K, m.body_root(), ws, out};
  seg.job.foot_lock = settings.foot_lock;
  if (path.kind == Path::Kind::Displacements)
    walk_displacements(seg, path, values);
  else
    walk_polyline(seg, path, values, segments_needed, dist.min);
  join_segments(out, m, K);
  if (settings.foot_lock && out.segment_motions.size() > 1)
    if (auto feet = align::guess_feet(*m.skeleton()))
      align::lock_feet(out.motion, {feet->left, feet->right});
  return out;
}

ChainReport report(const ChainResult& chain, const Model& model) {
  ChainReport r;
  const Motion& motion = chain.motion;
  const int body_root = model.body_root();
  const Polyline requested(chain.requested);
  r.path_length = requested.length();
  const auto states = align::root_states(motion, body_root);
  double sum = 0;
  for (int f = 0; f < motion.frames; ++f) {
    const double d = requested.distance(Eigen::Vector2d(states(f, 0), states(f, 1)));
    sum += d;
    r.max_path_distance = std::max(r.max_path_distance, d);
  }
  r.mean_path_distance = motion.frames ? sum / motion.frames : 0;
  const int last = motion.frames - 1;
  r.end_error = (Eigen::Vector2d(states(last, 0), states(last, 1)) - chain.requested.back()).norm();

  if (auto feet = align::guess_feet(*model.skeleton())) {
    const std::vector<int> f{feet->left, feet->right};
    const FootSlidingSettings fss;
    const FootSliding joins = foot_sliding(motion, f, fss, chain.joins);
    r.join_contacts = joins.contacts;
    r.join_sliding = joins.per_contact();
    r.join_planted_contacts = joins.planted_contacts;
    r.join_planted_sliding = joins.planted_per_contact();
    const FootSliding whole = foot_sliding(motion, f, fss);
    r.sliding = whole.per_contact();
    r.planted_sliding = whole.planted_per_contact();
    FootSliding seg;
    for (const Motion& s : chain.segment_motions) seg += foot_sliding(s, f, fss);
    r.segment_sliding = seg.per_contact();
    r.segment_planted_sliding = seg.planted_per_contact();
  }
  double frames = 0, jsum = 0;
  for (const auto& [a, b] : chain.joins) {
    const int lo = std::max(0, a - 1), hi = std::min(motion.frames, b + 1);
    if (hi - lo < 3) continue;
    const double n = hi - lo - 2;
    jsum += n * jitter(slice(motion, lo, hi), body_root);
    frames += n;
  }
  r.join_jitter = frames > 0 ? jsum / frames : 0;
  for (const Motion& s : chain.segment_motions)
    r.segment_jitter += jitter(s, body_root) / static_cast<double>(chain.segment_motions.size());
  r.reference_jitter = jitter(model.reference_motion(), body_root);
  return r;
}

std::string track_csv(const ChainResult& chain, const Model& model) {
  const Motion& m = chain.motion;
  const Eigen::MatrixXd p = joint_positions(m);
  std::vector<std::pair<const char*, int>> joints{{"root", model.body_root()}};
  if (auto feet = align::guess_feet(*model.skeleton())) {
    joints.emplace_back("left", feet->left);
    joints.emplace_back("right", feet->right);
  }
  std::ostringstream os;
  os << "kind,frame,x,y,z\n";
  char buf[160];
  for (const auto& [kind, j] : joints)
    for (int f = 0; f < m.frames; ++f) {
      std::snprintf(buf, sizeof buf, "%s,%d,%.4f,%.4f,%.4f\n", kind, f, p(f, 3 * j),
                    p(f, 3 * j + 1), p(f, 3 * j + 2));
      os << buf;
    }
  const Floor floor(m.skeleton->up());
  for (std::size_t i = 0; i < chain.requested.size(); ++i) {
    const Vec3 q = floor.to3(chain.requested[i]);
    std::snprintf(buf, sizeof buf, "path,%zu,%.4f,%.4f,%.4f\n", i, q.x(), q.y(), q.z());
    os << buf;
  }
  return os.str();
}

Footprints footprints(const ChainResult& chain, const Model& model) {
  Footprints out;
  const auto feet = align::guess_feet(*model.skeleton());
  if (!feet) return out;
  const Motion& m = chain.motion;
  const Floor floor(m.skeleton->up());
  const Eigen::MatrixXd p = joint_positions(m);
  for (int side = 0; side < 2; ++side) {
    const int foot = side == 0 ? feet->left : feet->right;
    for (const auto& run : align::detect_contacts(m, foot)) {
      Eigen::Vector2d sum(0, 0);
      for (int f = run.start; f < run.end; ++f)
        sum += floor.of(p.block<1, 3>(f, 3 * foot).transpose());
      (side == 0 ? out.left : out.right).push_back(sum / run.length());
    }
  }
  return out;
}

void save_plot(const ChainResult& chain, const Model& model, const std::filesystem::path& file,
               const std::string& title) {
  const Motion& m = chain.motion;
  const bool y_up = m.skeleton->up() == UpAxis::Y;
  plot::Figure fig(900, 800);
  plot::Axes& ax = fig.axes();
  ax.set_title(title);
  // Seen from above: (z, x) for Y-up (z x x = +y toward the viewer), (x, y) for Z-up.
  ax.set_xlabel(y_up ? "z (file units)" : "x (file units)");
  ax.set_ylabel(y_up ? "x (file units)" : "y (file units)");
  ax.set_equal_aspect();
  const int h = y_up ? 1 : 0, v = y_up ? 0 : 1;  // floor coordinates on the axes
  auto split = [&](const std::vector<Eigen::Vector2d>& pts) {
    std::pair<std::vector<double>, std::vector<double>> xy;
    for (const auto& q : pts) xy.first.push_back(q[h]), xy.second.push_back(q[v]);
    return xy;
  };
  const auto path = split(chain.requested);
  plot::LineOptions req;
  req.label = "requested path";
  req.color = plot::Color::hex(0xb0b0b0);
  req.width = 6;
  ax.line(path.first, path.second, req);
  const auto states = align::root_states(m, model.body_root());
  std::vector<double> x, y;
  for (int f = 0; f < m.frames; ++f) x.push_back(states(f, h)), y.push_back(states(f, v));
  plot::LineOptions root;
  root.label = "body root";
  root.color = plot::Color::hex(0x202020);
  root.width = 1.5;
  ax.line(x, y, root);
  const Footprints fp = footprints(chain, model);
  const auto l = split(fp.left), r = split(fp.right);
  plot::ScatterOptions ls, rs;
  ls.label = "left foot contacts";
  ls.color = plot::Color::hex(0x1f77b4);
  rs.label = "right foot contacts";
  rs.color = plot::Color::hex(0xd62728);
  if (!l.first.empty()) ax.scatter(l.first, l.second, ls);
  if (!r.first.empty()) ax.scatter(r.first, r.second, rs);
  std::vector<double> jx, jy;
  for (const auto& [a, b] : chain.joins) {
    const int f = (a + b) / 2;
    if (f < m.frames) jx.push_back(states(f, h)), jy.push_back(states(f, v));
  }
  plot::ScatterOptions js;
  js.label = "join (mid-blend)";
  js.color = plot::Color::hex(0x2ca02c);
  js.radius = 3;
  if (!jx.empty()) ax.scatter(jx, jy, js);
  ax.set_legend_corner(plot::Axes::Corner::BottomRight);
  fig.save(file);
}

}  // namespace gmi::chain
