#pragma once
// Whether a mesh bounds a solid: closedness, manifoldness, orientation, self-intersections.
#include "clumpkit/shape/mesh.hpp"

#include <string>
#include <vector>

namespace clumpkit::shape {

struct MeshHealth {
  std::size_t vertices = 0, faces = 0;
  std::size_t degenerate_faces = 0;     // repeated corner or collinear corners
  std::size_t border_edges = 0;         // edges with one face: holes
  std::size_t non_manifold_edges = 0;   // edges with more than two faces
  std::size_t misoriented_edges = 0;    // edges whose two faces disagree on winding
  std::size_t components = 0;           // face-connected pieces
  bool self_intersection_checked = false;
  std::size_t self_intersecting_pairs = 0;
  double signed_volume = 0;             // m^3; negative when the faces point inward

  bool watertight() const { return faces > 0 && border_edges == 0 && non_manifold_edges == 0; }
  bool manifold() const { return non_manifold_edges == 0; }
  bool consistently_oriented() const { return misoriented_edges == 0; }
  bool inverted() const { return watertight() && consistently_oriented() && signed_volume < 0; }
  bool self_intersecting() const { return self_intersecting_pairs > 0; }
  // A valid closed solid: watertight, manifold, consistently and outward oriented,
  // no degenerate faces, no self-intersections.
  bool closed_solid() const {
    return watertight() && consistently_oriented() && !inverted() && degenerate_faces == 0 &&
           self_intersection_checked && !self_intersecting();
  }
  // One line per problem, each naming the fix.
  std::vector<std::string> problems() const;
};

MeshHealth mesh_health(const Mesh& mesh);

// Throws clumpkit::Error listing the problems unless the mesh is a closed solid; an inverted
// but otherwise valid mesh is flipped in place and `warning` says so.
void require_closed_solid(Mesh& mesh, const std::string& what, std::string* warning);

}  // namespace clumpkit::shape
