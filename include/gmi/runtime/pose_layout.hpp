#pragma once
// The pose vector's channel layout (docs/method.md 2): per aligned frame, one vector of channels()
// entries for R rotation joints (the body root first):
//   [0, 4)              root state of the body root: floor0, floor1, height (file units), heading
//                       (radians), as align::root_states gives them
//   [4, 4 + 3R)         rotation vectors (radians), joint k at [rotation(k), rotation(k) + 3),
//                       relative to the reference's rotation of that joint at frame t:
//                       R = R_ref(t) * exp(v). For the body root the rotation is its tilt (heading
//                       removed).
//   [4 + 3R]            the timing channel: time increment dA(t) = A(t) - A(t-1) in sample frames
//                       (0 at t = 0).

namespace gmi {

class PoseLayout {
 public:
  // Root-state channels, in the order of align::root_states.
  static constexpr int kFloor0 = 0;
  static constexpr int kFloor1 = 1;
  static constexpr int kHeight = 2;
  static constexpr int kHeading = 3;
  static constexpr int kRootChannels = 4;

  // R >= 0 rotation joints.
  explicit constexpr PoseLayout(int rotation_joints) : r_(rotation_joints) {}

  constexpr int rotation_joints() const { return r_; }  // R
  // First of the three channels of rotation joint k (0 <= k < R).
  constexpr int rotation(int k) const { return kRootChannels + 3 * k; }
  constexpr int first_rotation() const { return kRootChannels; }
  constexpr int rotation_channels() const { return 3 * r_; }  // 3R
  constexpr int timing() const { return kRootChannels + 3 * r_; }
  constexpr int channels() const { return timing() + 1; }  // 5 + 3R

 private:
  int r_ = 0;
};

}  // namespace gmi
