#include "render/mesh.h"

#include <cmath>

#include <Eigen/Core>

namespace tocsim::render {
namespace {

constexpr float kPi = 3.14159265358979f;

void Push(MeshData* m, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  m->vertices.insert(m->vertices.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
}

}  // namespace

MeshData UnitBox() {
  MeshData m;
  // for each face: its normal and two in-plane axes (u x v = n, so triangles wind outward)
  const Eigen::Vector3f faces[6][3] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
  for (const auto& f : faces) {
    const Eigen::Vector3f c = 0.5f * f[0], u = 0.5f * f[1], v = 0.5f * f[2];
    const Eigen::Vector3f p00 = c - u - v, p10 = c + u - v, p11 = c + u + v, p01 = c - u + v;
    for (const Eigen::Vector3f& p : {p00, p10, p11, p00, p11, p01}) Push(&m, p, f[0]);
  }
  return m;
}

MeshData UnitCylinder(int segments) {
  MeshData m;
  for (int i = 0; i < segments; ++i) {
    const float a0 = 2 * kPi * i / segments, a1 = 2 * kPi * (i + 1) / segments;
    const Eigen::Vector3f r0(std::cos(a0), std::sin(a0), 0), r1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f up(0, 0, 0.5f), down(0, 0, -0.5f);
    // side: smooth normals
    Push(&m, r0 + down, r0);
    Push(&m, r1 + down, r1);
    Push(&m, r1 + up, r1);
    Push(&m, r0 + down, r0);
    Push(&m, r1 + up, r1);
    Push(&m, r0 + up, r0);
    // caps
    Push(&m, up, Eigen::Vector3f::UnitZ());
    Push(&m, r0 + up, Eigen::Vector3f::UnitZ());
    Push(&m, r1 + up, Eigen::Vector3f::UnitZ());
    Push(&m, down, -Eigen::Vector3f::UnitZ());
    Push(&m, r1 + down, -Eigen::Vector3f::UnitZ());
    Push(&m, r0 + down, -Eigen::Vector3f::UnitZ());
  }
  return m;
}

MeshData UnitSphere(int slices, int stacks) {
  MeshData m;
  const auto at = [&](int i, int j) {
    const float th = kPi * j / stacks, ph = 2 * kPi * i / slices;
    return Eigen::Vector3f(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const Eigen::Vector3f a = at(i, j), b = at(i, j + 1), c = at(i + 1, j + 1), d = at(i + 1, j);
      for (const Eigen::Vector3f& p : {a, b, c, a, c, d}) Push(&m, p, p);
    }
  }
  return m;
}

MeshData FromTriangles(const model::TriangleMesh& mesh) {
  MeshData m;
  const auto vertex = [&](std::uint32_t k) {
    return Eigen::Vector3f(mesh.positions[3 * k], mesh.positions[3 * k + 1],
                           mesh.positions[3 * k + 2]);
  };
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3f a = vertex(mesh.indices[3 * t]), b = vertex(mesh.indices[3 * t + 1]),
                          c = vertex(mesh.indices[3 * t + 2]);
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0f)) continue;
    for (const Eigen::Vector3f& p : {a, b, c}) Push(&m, p, n.normalized());
  }
  return m;
}

}  // namespace tocsim::render
