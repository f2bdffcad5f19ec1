#pragma once
// JSON forms of Eigen vectors and matrices (row lists) and of mesh measurements, SI units; private
// to libshape/src (the public headers carry no JSON).
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_properties.hpp"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace clumpkit::shape {

inline nlohmann::json to_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline nlohmann::json to_json(const Eigen::Matrix3d& m) {
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}
// Throws clumpkit::Error naming `what` when the value is not a list of 3 numbers / 3x3 numbers.
Eigen::Vector3d vector3_from_json(const nlohmann::json& j, const std::string& what);
Eigen::Matrix3d matrix3_from_json(const nlohmann::json& j, const std::string& what);

nlohmann::json to_json(const MeshProperties& p);
nlohmann::json to_json(const MeshHealth& h);

}  // namespace clumpkit::shape
