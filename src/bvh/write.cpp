#include <cmath>
#include <string>
#include <vector>

#include "gmi/bvh/document.hpp"
#include "gmi/core/charconv.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"

namespace gmi::bvh {
namespace {

void append_number(std::string& out, double v, int precision) {
  if (v == 0) v = 0;  // no "-0"
  char buf[64];
  out.append(buf, to_chars_general(buf, buf + sizeof buf, v, precision));
}

void append_shortest(std::string& out, double v) {
  char buf[64];
  out.append(buf, to_chars_shortest(buf, buf + sizeof buf, v));
}

struct Writer {
  const Document& doc;
  int precision;
  std::vector<std::vector<int>> children;
  std::vector<int> order;  // joints in written (depth-first) order
  std::string out;

  void indent(int depth) { out.append(static_cast<std::size_t>(depth), '\t'); }

  void vec3(const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, v[k], precision);
    }
  }

  void joint(int j, int depth) {
    const Joint& jt = doc.joints[static_cast<std::size_t>(j)];
    order.push_back(j);
    indent(depth);
    out += jt.parent < 0 ? "ROOT " : "JOINT ";
    out += jt.name;
    out += '\n';
    indent(depth);
    out += "{\n";
    indent(depth + 1);
    out += "OFFSET";
    vec3(jt.offset);
    out += '\n';
    if (!jt.channels.empty()) {
      indent(depth + 1);
      out += "CHANNELS ";
      out += std::to_string(jt.channels.size());
      for (ChannelType c : jt.channels) {
        out += ' ';
        out += to_string(c);
      }
      out += '\n';
    }
    for (int c : children[static_cast<std::size_t>(j)]) joint(c, depth + 1);
    if (jt.has_end_site) {
      indent(depth + 1);
      out += "End Site\n";
      indent(depth + 1);
      out += "{\n";
      indent(depth + 2);
      out += "OFFSET";
      vec3(jt.end_site);
      out += '\n';
      indent(depth + 1);
      out += "}\n";
    }
    indent(depth);
    out += "}\n";
  }
};

}  // namespace

std::string write(const Document& doc, const WriteOptions& options) {
  if (options.precision < 1 || options.precision > 17)
    fail("bvh write", "precision " + std::to_string(options.precision),
         "1 to 17 significant digits");
  if (doc.joints.empty()) fail("bvh write", "document has no joints");
  const int n = static_cast<int>(doc.joints.size());
  if (doc.frames.cols() != doc.channel_count())
    fail("bvh write", "frame table has " + std::to_string(doc.frames.cols()) +
                          " columns but the joints have " + std::to_string(doc.channel_count()) +
                          " channels");
  Writer w{
      doc, options.precision, std::vector<std::vector<int>>(static_cast<std::size_t>(n)), {}, {}};
  int root = -1;
  for (int j = 0; j < n; ++j) {
    const Joint& jt = doc.joints[static_cast<std::size_t>(j)];
    if (jt.parent < 0) {
      if (root >= 0)
        fail("bvh write",
             "joints '" + doc.joints[static_cast<std::size_t>(root)].name + "' and '" + jt.name +
                 "' are both roots",
             "one ROOT");
      root = j;
    } else if (jt.parent >= j) {
      fail("bvh write", "joint '" + jt.name + "' comes before its parent",
           "parents before children");
    } else {
      w.children[static_cast<std::size_t>(jt.parent)].push_back(j);
    }
    if (jt.first_channel < 0 ||
        jt.first_channel + static_cast<long>(jt.channels.size()) > doc.frames.cols())
      fail("bvh write", "joint '" + jt.name + "' has first_channel " +
                            std::to_string(jt.first_channel) + " outside the frame table");
  }
  if (root < 0) fail("bvh write", "no root joint");
  // A file gmi writes must read back: no NaN or inf anywhere (the parser refuses them).
  if (!(doc.frame_time > 0) || !std::isfinite(doc.frame_time))
    fail("bvh write", "frame time " + std::to_string(doc.frame_time) + " is not a positive number");
  for (const Joint& jt : doc.joints)
    if (!jt.offset.allFinite() || !jt.end_site.allFinite())
      fail("bvh write", "joint '" + jt.name + "' has a non-finite OFFSET");
  if (!doc.frames.allFinite()) {
    Eigen::Index bad = 0;
    while (bad + 1 < doc.frames.rows() && doc.frames.row(bad).allFinite()) ++bad;
    fail("bvh write", "frame " + std::to_string(bad) + " holds a non-finite number (NaN or inf)",
         "the motion was computed from non-finite input");
  }

  const Eigen::Index frames = doc.frames.rows();
  w.out.reserve(
      static_cast<std::size_t>(4096 + frames * doc.frames.cols() * (options.precision + 4)));
  w.out += "HIERARCHY\n";
  w.joint(root, 0);
  w.out += "MOTION\nFrames: ";
  w.out += std::to_string(frames);
  w.out += "\nFrame Time: ";
  append_shortest(w.out, doc.frame_time);
  w.out += '\n';
  for (Eigen::Index f = 0; f < frames; ++f) {
    bool first = true;
    for (int j : w.order) {
      const Joint& jt = doc.joints[static_cast<std::size_t>(j)];
      for (std::size_t k = 0; k < jt.channels.size(); ++k) {
        if (!first) w.out += ' ';
        first = false;
        append_number(w.out, doc.frames(f, jt.first_channel + static_cast<Eigen::Index>(k)),
                      options.precision);
      }
    }
    w.out += '\n';
  }
  return std::move(w.out);
}

void write(const Document& doc, const std::filesystem::path& path, const WriteOptions& options) {
  const std::string text = write(doc, options);  // validate before touching the file system
  write_file_atomic(path, text);
}

}  // namespace gmi::bvh
