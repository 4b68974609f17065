#pragma once
// Foot sliding (docs/method.md 9): how far a foot joint travels horizontally while it should be
// planted. A contact frame of a foot joint is one where the joint is within `height` of its lowest
// height in the motion and moves slower than `speed` horizontally (central differences, one-sided
// at the ends); consecutive contact frames form a contact run; the run's travel is the joint's
// horizontal path length over it. Always report it beside the captured samples' own figure measured
// the same way.

#include <utility>
#include <vector>

#include "gmi/motion/motion.hpp"

namespace gmi {

struct FootSlidingSettings {
  double height = 8.0;  // file units above the joint's lowest height (default 8 cm)
  double speed = 30.0;  // file units per second, horizontal (default 30 cm/s)
  int min_frames = 2;   // shorter runs are not contacts (default 2 frames)
};

struct FootSliding {
  int contacts = 0;   // contact runs over all feet
  double travel = 0;  // summed horizontal travel during contacts, file units
  double per_contact() const { return contacts ? travel / contacts : 0.0; }
};

// feet: joint indices (e.g. both foot joints). Accumulates over the feet.
FootSliding foot_sliding(const Motion& motion, const std::vector<int>& feet,
                         const FootSlidingSettings& settings = {});
// The same, counting only the contact runs that overlap one of `windows` (frame ranges [first,
// last)), e.g. the joins of a footstep chain.
FootSliding foot_sliding(const Motion& motion, const std::vector<int>& feet,
                         const FootSlidingSettings& settings,
                         const std::vector<std::pair<int, int>>& windows);

}  // namespace gmi
