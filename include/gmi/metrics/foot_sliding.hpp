#pragma once
// Foot sliding (docs/method.md 9): how far a foot joint travels horizontally while it should be
// planted. A contact frame of a foot joint is one where the joint is within `height` of its lowest
// height in the motion and moves slower than `speed` horizontally (central differences, one-sided
// at the ends); consecutive contact frames form a contact run; the run's travel is the joint's
// horizontal path length over it. Always report it beside the captured samples' own figure measured
// the same way.
//
// The ankle of a walking foot rolls while the foot is planted (heel strike, then the heel rising
// about the toe: about 2 cm per contact in the Bandai walks), so a foot joint's travel is not
// skating alone. The planted figure measures the part of the foot on the floor: for a foot joint
// whose only child is a toe joint, a planted run is a run of frames where the ankle or the toe is
// in contact (the rule above, each joint against its own lowest height), and its travel is the
// toe's while the toe is in contact, else the ankle's (align::lock_feet holds the same point).
// A foot without a toe: the planted figure is the joint's own.

#include <optional>
#include <utility>
#include <vector>

#include "gmi/motion/motion.hpp"

namespace gmi {

struct FootSlidingSettings {
  // File units above the joint's lowest height, and per second horizontally; unset (the default):
  // 8 and 30 times align::body_scale(skeleton), 8 cm and 30 cm/s on the Bandai skeleton.
  std::optional<double> height;
  std::optional<double> speed;
  int min_frames = 2;   // shorter runs are not contacts (default 2 frames)
};

struct FootSliding {
  int contacts = 0;   // contact runs of the foot joints, over all feet
  double travel = 0;  // summed horizontal travel of the foot joints during them, file units
  int planted_contacts = 0;   // planted runs (ankle or toe in contact), over all feet
  double planted_travel = 0;  // summed horizontal travel of the planted point during them
  double per_contact() const { return contacts ? travel / contacts : 0.0; }
  double planted_per_contact() const {
    return planted_contacts ? planted_travel / planted_contacts : 0.0;
  }
  FootSliding& operator+=(const FootSliding& o) {
    contacts += o.contacts;
    travel += o.travel;
    planted_contacts += o.planted_contacts;
    planted_travel += o.planted_travel;
    return *this;
  }
};

// feet: joint indices (e.g. both foot joints). Accumulates over the feet.
FootSliding foot_sliding(const Motion& motion, const std::vector<int>& feet,
                         const FootSlidingSettings& settings = {});
// The same, counting only the contact (and planted) runs that overlap one of `windows` (frame
// ranges [first, last)), e.g. the joins of a footstep chain.
FootSliding foot_sliding(const Motion& motion, const std::vector<int>& feet,
                         const FootSlidingSettings& settings,
                         const std::vector<std::pair<int, int>>& windows);

}  // namespace gmi
