#include <array>

#include "gmi/bvh/document.hpp"

namespace gmi::bvh {

std::string_view to_string(ChannelType c) {
  static constexpr std::array<std::string_view, 6> names = {"Xposition", "Yposition", "Zposition",
                                                            "Xrotation", "Yrotation", "Zrotation"};
  return names[static_cast<int>(c)];
}

std::optional<ChannelType> parse_channel(std::string_view text) {
  for (int i = 0; i < 6; ++i) {
    const auto c = static_cast<ChannelType>(i);
    const std::string_view name = to_string(c);
    if (text.size() != name.size()) continue;
    bool same = true;
    for (std::size_t k = 0; k < name.size() && same; ++k) {
      const char a = text[k] >= 'A' && text[k] <= 'Z' ? static_cast<char>(text[k] + 32) : text[k];
      const char b = name[k] >= 'A' && name[k] <= 'Z' ? static_cast<char>(name[k] + 32) : name[k];
      same = a == b;
    }
    if (same) return c;
  }
  return std::nullopt;
}

bool is_position(ChannelType c) {
  return static_cast<int>(c) < 3;
}
int channel_axis(ChannelType c) {
  return static_cast<int>(c) % 3;
}

int Document::channel_count() const {
  int n = 0;
  for (const Joint& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

std::optional<int> Document::find(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

}  // namespace gmi::bvh
