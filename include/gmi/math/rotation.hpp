#pragma once
// Rotations on Eigen: Euler angles in the six BVH orders, quaternions, rotation matrices,
// exponential/log maps and slerp. Angles at this interface are in degrees for Euler angles (as BVH
// writes them) and radians for rotation vectors (exponential map).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>

namespace gmi {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// The order in which a BVH line lists its rotation channels. ZXY means the channels are
// "Zrotation Xrotation Yrotation" and the joint's local rotation is R = Rz(a0) * Rx(a1) * Ry(a2)
// (the BVH convention: the first listed channel is the outermost rotation).
enum class EulerOrder { XYZ, XZY, YXZ, YZX, ZXY, ZYX };

// "ZXY" etc.; parse returns nullopt for anything else (case-sensitive, exactly 3 letters).
std::string_view to_string(EulerOrder order);
std::optional<EulerOrder> parse_euler_order(std::string_view text);
// Axis index (0 = X, 1 = Y, 2 = Z) of the i-th rotation of `order`, i in 0..2.
int euler_axis(EulerOrder order, int i);

// angles_deg[i] is the angle about euler_axis(order, i), in degrees.
Quat euler_to_quat(const Vec3& angles_deg, EulerOrder order);
Mat3 euler_to_matrix(const Vec3& angles_deg, EulerOrder order);
// Inverse of euler_to_quat: angles in degrees with the middle angle in [-90, 90] (for the
// asymmetric orders); at gimbal lock the first angle takes the whole free rotation, the last is 0.
Vec3 quat_to_euler(const Quat& q, EulerOrder order);
// Among all angle triples giving q, the one nearest `hint` (degrees), so that an animation curve
// written back to BVH stays continuous from frame to frame.
Vec3 quat_to_euler_near(const Quat& q, EulerOrder order, const Vec3& hint_deg);

// Rotation vector (axis * angle, radians, angle in [0, pi]) of a unit quaternion.
Vec3 log_map(const Quat& q);
// The representative of log(q) nearest `hint` (v + 2 pi k axis for integer k, and the
// antipodal branch), so a sequence of rotation vectors stays continuous.
Vec3 log_map_near(const Quat& q, const Vec3& hint);
// Unit quaternion of a rotation vector (radians). Accurate for |v| -> 0 (Taylor expansion).
Quat exp_map(const Vec3& v);

// Spherical linear interpolation along the shorter arc; t in [0, 1] (others extrapolate).
Quat slerp(const Quat& a, const Quat& b, double t);
// out[j] = slerp(a[j], b[j], t) for j < n and unit a[j], b[j], to rounding (within 1e-15 per
// coefficient for t in [0, 1], a few 1e-15 extrapolating), for less: per pair one acos, sin and cos (four pairs per call of glibc's vector
// math on AVX2 CPUs unless GMI_NO_AVX2 is set) instead of acos and three sines, from
// sin((1 - t) theta) = sin(theta) cos(t theta) - cos(theta) sin(t theta), and the arc's result not
// renormalized (unit to a few 1e-16 for unit inputs; slerp normalizes any input). out may be a or b.
void slerp_batch(const Quat* a, const Quat* b, double t, int n, Quat* out);

// Rotation about the up axis (unit vector `up`, e.g. (0,1,0)) by `angle` radians.
Quat yaw_rotation(double angle, const Vec3& up);
// Heading angle (radians, in (-pi, pi]) of a rotation about `up`: the angle about `up` of the
// rotation's image of the forward axis projected on the floor. `forward` must be orthogonal to up.
double heading_angle(const Quat& q, const Vec3& up, const Vec3& forward);

}  // namespace gmi
