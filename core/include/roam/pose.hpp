// roam/pose.hpp — rotation matrices from the parameters users write: a 2D angle, a 3D unit
// quaternion. A pose maps the obstacle frame to the world frame: x_world = c + R x_obstacle.
#ifndef ROAM_POSE_HPP_INCLUDED
#define ROAM_POSE_HPP_INCLUDED

#include "roam/math.hpp"

namespace roam {

/// Counter-clockwise rotation by `angle_rad` (obstacle → world).
template <typename S>
inline Matrix<S, 2> rotation_2d(S angle_rad) {
  const math::SinCos<S> t = math::sin_cos(angle_rad);
  const S c = t.cos, s = t.sin;
  Matrix<S, 2> r;
  r << c, -s, s, c;
  return r;
}

/// Rotation matrix of the unit quaternion (w, x, y, z) (obstacle → world). The quaternion is
/// normalized here, so a slightly denormalized table value still gives a proper rotation;
/// callers that take user input should reject quaternions far from unit length.
template <typename S>
inline Matrix<S, 3> rotation_from_quaternion(S w, S x, S y, S z) {
  const S n = math::sqrt(w * w + x * x + y * y + z * z);
  if (!(n > S(0))) return Matrix<S, 3>::Identity();
  w /= n;
  x /= n;
  y /= n;
  z /= n;
  Matrix<S, 3> r;
  r << S(1) - S(2) * (y * y + z * z), S(2) * (x * y - w * z), S(2) * (x * z + w * y),
      S(2) * (x * y + w * z), S(1) - S(2) * (x * x + z * z), S(2) * (y * z - w * x),
      S(2) * (x * z - w * y), S(2) * (y * z + w * x), S(1) - S(2) * (x * x + y * y);
  return r;
}

}  // namespace roam

#endif  // ROAM_POSE_HPP_INCLUDED
