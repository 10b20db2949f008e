#pragma once
// Common small types. Eigen types at API boundaries (STYLE.md 12).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace granpack {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

}  // namespace granpack
