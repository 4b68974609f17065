#pragma once
// BVH text <-> document. The document is the file's content, faithfully: hierarchy (joints in file
// order, parents, OFFSETs, CHANNELS, End Sites) and the frame table (raw channel values). It knows
// nothing of Motion; gmi/motion/bvh_io.hpp converts.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gmi::bvh {

enum class ChannelType { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
std::string_view to_string(ChannelType c);
// "Xposition" ... "Zrotation" (ASCII case-insensitive, as some exporters write "xrotation");
// nullopt for anything else.
std::optional<ChannelType> parse_channel(std::string_view text);
// True for X/Y/Zposition.
bool is_position(ChannelType c);
// 0, 1, 2 for the X, Y, Z channel of either kind.
int channel_axis(ChannelType c);

struct Joint {
  std::string name;
  int parent = -1;                    // index into Document::joints, -1 for the ROOT
  Eigen::Vector3d offset{0, 0, 0};    // OFFSET, in file units
  std::vector<ChannelType> channels;  // CHANNELS in file order (0 to 6)
  bool has_end_site = false;
  Eigen::Vector3d end_site{0, 0, 0};  // End Site OFFSET, when has_end_site
  int first_channel = 0;              // column of this joint's first channel in Document::frames
};

struct Document {
  std::vector<Joint> joints;  // file order; parents come before children
  double frame_time = 0;      // seconds per frame ("Frame Time:")
  // frames x channel_count(): one row per frame, columns in channel order of the file.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> frames;
  int channel_count() const;
  int frame_count() const { return static_cast<int>(frames.rows()); }
  // Index of the joint with this name, or nullopt.
  std::optional<int> find(std::string_view name) const;
};

// Parses BVH text. `source` names the text in errors (usually the file path). Throws gmi::Error
// with "source:line: what; expected ..." for any malformed input: a truncated file, a frame line
// with too few or too many numbers (the message names the frame), an unknown channel, a duplicate
// joint name, a `Frames:` count that disagrees with the frame lines, a non-number, NaN or inf, a
// `Frame Time:` outside 0.00001 to 60 seconds. Control bytes in quoted tokens are shown as \xNN.
// Accepts tabs, CRLF/LF mixes, trailing spaces, blank lines, scientific notation, numbers such as
// ".0083333" or "+1.5", 0 to 6 channels per joint in any order. Each non-blank line after
// `Frame Time:` is one frame; messages count frames from 0 and lines from 1.
Document parse(std::string_view text, const std::string& source = "<bvh>");
Document read(const std::filesystem::path& path);

struct WriteOptions {
  int precision = 6;  // significant decimals of every number written (default 6, 1..17)
};
// BVH text with tab indentation and LF line ends; the frame time is written with the shortest
// decimal that reads back exactly. Joints are written depth-first (the parser's order). Throws
// gmi::Error when the document is inconsistent (frames.cols() != channel_count(), bad parent).
std::string write(const Document& doc, const WriteOptions& options = {});
// Atomic: writes a temporary file, then renames it over `path`.
void write(const Document& doc, const std::filesystem::path& path,
           const WriteOptions& options = {});

}  // namespace gmi::bvh
