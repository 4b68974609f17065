#include "gmi/runtime/mode.hpp"

namespace gmi {

std::string_view to_string(Mode mode) {
  switch (mode) {
    case Mode::PerPose:
      return "per-pose";
    case Mode::PerElement:
      return "per-element";
    case Mode::Rbf:
      return "rbf";
    case Mode::Trend:
      return "trend";
    case Mode::BlendSpace:
      return "blend-space";
  }
  return "?";
}

std::optional<Mode> parse_mode(std::string_view t) {
  if (t == "per-pose") return Mode::PerPose;
  if (t == "per-element") return Mode::PerElement;
  if (t == "rbf") return Mode::Rbf;
  if (t == "trend") return Mode::Trend;
  if (t == "blend-space") return Mode::BlendSpace;
  return std::nullopt;
}

}  // namespace gmi
