#pragma once
/// \file PRIVATE to src/render: unit primitives as triangle lists of (position, normal).

#include <vector>

#include "model/robot_description.h"

namespace tocsim::render {

/// Interleaved x, y, z, nx, ny, nz per vertex; three vertices per triangle, outward normals.
struct MeshData {
  std::vector<float> vertices;
  int vertex_count() const { return static_cast<int>(vertices.size() / 6); }
};

/// The cube [-0.5, 0.5]^3 (scale by the URDF box size).
MeshData UnitBox();
/// Radius 1, z in [-0.5, 0.5], with caps (scale by r, r, length): URDF's cylinder axis is z.
MeshData UnitCylinder(int segments);
/// Radius 1.
MeshData UnitSphere(int slices, int stacks);
/// A visual mesh's triangles, flat-shaded: each triangle's normal from its winding (counter-
/// clockwise seen from outside, as STL, OBJ and Collada wind them). Degenerate triangles dropped.
MeshData FromTriangles(const model::TriangleMesh& mesh);

}  // namespace tocsim::render
