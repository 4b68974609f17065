#include "gmi/runtime/extractor_settings.hpp"

namespace gmi {

std::string_view to_string(ExtractorKind k) {
  switch (k) {
    case ExtractorKind::Explicit:
      return "explicit";
    case ExtractorKind::EndEffector:
      return "end-effector";
    case ExtractorKind::RootDisplacement:
      return "root-displacement";
    case ExtractorKind::HeadingChange:
      return "heading-change";
    case ExtractorKind::MeanSpeed:
      return "mean-speed";
    case ExtractorKind::Footprints:
      return "footprints";
  }
  return "?";
}

std::optional<ExtractorKind> parse_extractor(std::string_view t) {
  if (t == "explicit") return ExtractorKind::Explicit;
  if (t == "end-effector") return ExtractorKind::EndEffector;
  if (t == "root-displacement") return ExtractorKind::RootDisplacement;
  if (t == "heading-change") return ExtractorKind::HeadingChange;
  if (t == "mean-speed") return ExtractorKind::MeanSpeed;
  if (t == "footprints") return ExtractorKind::Footprints;
  return std::nullopt;
}

int ExtractorSettings::dimension() const {
  switch (kind) {
    case ExtractorKind::Explicit:
      return 0;
    case ExtractorKind::EndEffector:
      return 2;
    case ExtractorKind::RootDisplacement:
      return 2;
    case ExtractorKind::HeadingChange:
      return 1;
    case ExtractorKind::MeanSpeed:
      return 1;
    case ExtractorKind::Footprints:
      return 4;
  }
  return 0;
}

}  // namespace gmi
