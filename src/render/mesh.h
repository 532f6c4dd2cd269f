#pragma once
/// \file PRIVATE to src/render: unit primitives as triangle lists of (position, normal).

#include <vector>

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

}  // namespace tocsim::render
