// Visual meshes in a URDF: found as ROS tools find them, read with their triangles and winding,
// scaled, and every bad mesh refused at the URDF's file:line naming the link.
#include "io/mesh_reader.h"

#include <cstdint>
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "io/urdf_reader.h"
#include "test_util.h"

namespace tocsim::io {
namespace {

namespace fs = std::filesystem;

// a closed tetrahedron, outward winding, as binary STL (file units)
void WriteTetraStl(const fs::path& p) {
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int tri[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::ofstream f(p, std::ios::binary);
  f << std::string(80, ' ');
  const std::uint32_t n = 4;
  f.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tri) {
    const float normal[3] = {0, 0, 0};
    f.write(reinterpret_cast<const char*>(normal), 12);
    for (int k : t) f.write(reinterpret_cast<const char*>(v[k]), 12);
    const std::uint16_t attr = 0;
    f.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

// the cube [-1, 1]^3, outward winding, as OBJ with quads (assimp triangulates them)
void WriteCubeObj(const fs::path& p) {
  std::ofstream f(p);
  for (int k = 0; k < 8; ++k) {
    f << "v " << ((k & 1) ? 1 : -1) << " " << ((k & 2) ? 1 : -1) << " " << ((k & 4) ? 1 : -1)
      << "\n";
  }
  // 1-based: bit 0 is x, bit 1 y, bit 2 z; each face counter-clockwise seen from outside
  f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

// SimpleUrdf with a visual `geometry` on the base link (line 3 is the base link's element)
std::string UrdfWithVisual(const std::string& geometry) {
  std::string u = testing::SimpleUrdf();
  const std::string at = "    <collision><origin xyz=\"0 0 0.03\"/>";
  u.insert(u.find(at), "    <visual><geometry>" + geometry + "</geometry></visual>\n");
  return u;
}

core::Result<model::RobotDescription> ReadIn(const fs::path& dir, const std::string& geometry,
                                             const std::string& name = "r.urdf") {
  const fs::path urdf = dir / name;
  std::ofstream(urdf) << UrdfWithVisual(geometry);
  return ReadUrdfFile(urdf.string(), name);
}

double SignedVolume(const model::TriangleMesh& m) {
  double v = 0.0;
  const auto at = [&](std::uint32_t k) {
    return Eigen::Vector3d(m.positions[3 * k], m.positions[3 * k + 1], m.positions[3 * k + 2]);
  };
  for (int t = 0; t < m.triangle_count(); ++t) {
    v += at(m.indices[3 * t]).dot(at(m.indices[3 * t + 1]).cross(at(m.indices[3 * t + 2]))) / 6;
  }
  return v;
}

TEST(MeshReader, StlVisualIsReadWithItsTrianglesAndScale) {
  testing::TempDir dir;
  WriteTetraStl(dir.path() / "tetra.stl");
  auto r = ReadIn(dir.path(), "<mesh filename=\"tetra.stl\" scale=\"0.5 0.25 2\"/>");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const model::Geometry& g = r->links[0].visuals.at(0).geometry;
  ASSERT_EQ(g.type, model::GeometryType::kMesh);
  ASSERT_TRUE(g.mesh);
  EXPECT_EQ(g.mesh->triangle_count(), 4);
  EXPECT_EQ(g.mesh->vertex_count(), 4);                 // shared corners joined
  EXPECT_NEAR(SignedVolume(*g.mesh), 1.0 / 6.0, 1e-7);  // outward: positive
  EXPECT_EQ(g.mesh_scale, Eigen::Vector3d(0.5, 0.25, 2));
  EXPECT_EQ(fs::path(g.mesh_path), (dir.path() / "tetra.stl").lexically_normal());
  EXPECT_EQ(g.mesh_uri, "tetra.stl");
}

TEST(MeshReader, ObjQuadsAreTriangulatedKeepingTheWinding) {
  testing::TempDir dir;
  WriteCubeObj(dir.path() / "cube.obj");
  auto r = ReadIn(dir.path(), "<mesh filename=\"cube.obj\"/>");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const model::TriangleMesh& m = *r->links[0].visuals.at(0).geometry.mesh;
  EXPECT_EQ(m.triangle_count(), 12);
  EXPECT_NEAR(SignedVolume(m), 8.0, 1e-6);
}

// a Collada triangle in millimetres with Z up: read in metres, z kept as z (as ROS reads it)
constexpr const char* kZUpMillimetreDae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri">
      <mesh>
        <source id="tri-pos">
          <float_array id="tri-pos-array" count="9">0 0 0 1 0 0 0 0 2</float_array>
          <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
            <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
          </accessor></technique_common>
        </source>
        <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
        <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene" name="Scene">
      <node id="n" name="n"><instance_geometry url="#tri"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>)";

TEST(MeshReader, ColladaKeepsItsUpAxisAndAppliesItsUnit) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "tri.dae") << kZUpMillimetreDae;
  auto r = ReadIn(dir.path(), "<mesh filename=\"tri.dae\"/>");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const model::TriangleMesh& m = *r->links[0].visuals.at(0).geometry.mesh;
  ASSERT_EQ(m.triangle_count(), 1);
  const std::vector<float> expected = {0, 0, 0, 0.001f, 0, 0, 0, 0, 0.002f};
  ASSERT_EQ(m.positions.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_NEAR(m.positions[k], expected[k], 1e-9) << k;
  }
}

TEST(MeshReader, PackageUriIsFoundBesideTheUrdfAndOnRosPackagePath) {
  testing::TempDir dir;
  // the description-package layout: PKG/urdf/r.urdf names package://PKG/meshes/m.stl
  fs::create_directories(dir.path() / "my_description" / "urdf");
  fs::create_directories(dir.path() / "my_description" / "meshes");
  WriteTetraStl(dir.path() / "my_description" / "meshes" / "m.stl");
  const std::string uri = "<mesh filename=\"package://my_description/meshes/m.stl\"/>";
  auto beside = ReadIn(dir.path() / "my_description" / "urdf", uri);
  ASSERT_TRUE(beside.ok()) << beside.error().ToString();
  // elsewhere, the package is found on ROS_PACKAGE_PATH (a folder that holds packages)
  testing::TempDir elsewhere;
  ASSERT_FALSE(ReadIn(elsewhere.path(), uri).ok());
  ::setenv("ROS_PACKAGE_PATH", (dir.path() / "nothing:").string().append(dir.path()).c_str(), 1);
  auto found = ReadIn(elsewhere.path(), uri);
  ::unsetenv("ROS_PACKAGE_PATH");
  ASSERT_TRUE(found.ok()) << found.error().ToString();
  EXPECT_EQ(found->links[0].visuals[0].geometry.mesh_path,
            beside->links[0].visuals[0].geometry.mesh_path);
}

TEST(MeshReader, FileUriIsAnAbsolutePath) {
  testing::TempDir dir;
  WriteTetraStl(dir.path() / "t.stl");
  const std::string uri = "file://" + (dir.path() / "t.stl").string();
  fs::create_directories(dir.path() / "sub");
  auto r = ReadIn(dir.path() / "sub", "<mesh filename=\"" + uri + "\"/>");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
}

TEST(MeshReader, AMissingMeshNamesTheUrdfLineTheLinkAndThePath) {
  testing::TempDir dir;
  auto r = ReadIn(dir.path(), "<mesh filename=\"nope.stl\"/>");
  ASSERT_FALSE(r.ok());
  const std::string msg = r.error().ToString();
  EXPECT_EQ(msg.rfind("r.urdf:3: error: link base_link: mesh 'nope.stl': no such file", 0), 0u)
      << msg;
  EXPECT_EQ(r.error().exit_code(), 2);
  auto pkg = ReadIn(dir.path(), "<mesh filename=\"package://no_such_pkg/m.stl\"/>");
  ASSERT_FALSE(pkg.ok());
  EXPECT_NE(pkg.error().ToString().find("package 'no_such_pkg' not found"), std::string::npos)
      << pkg.error().ToString();
}

TEST(MeshReader, AnUnreadableOrEmptyMeshIsBadInput) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "junk.stl") << "this is not a mesh";
  auto junk = ReadIn(dir.path(), "<mesh filename=\"junk.stl\"/>");
  ASSERT_FALSE(junk.ok());
  EXPECT_NE(junk.error().ToString().find("r.urdf:3: error: link base_link: "), std::string::npos);
  EXPECT_EQ(junk.error().exit_code(), 2);
  // an OBJ with vertices and no faces: nothing to draw
  std::ofstream(dir.path() / "points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  auto points = ReadIn(dir.path(), "<mesh filename=\"points.obj\"/>");
  ASSERT_FALSE(points.ok());
  EXPECT_EQ(points.error().exit_code(), 2);
}

TEST(MeshReader, ANonPositiveScaleIsRefused) {
  testing::TempDir dir;
  WriteTetraStl(dir.path() / "t.stl");
  auto r = ReadIn(dir.path(), "<mesh filename=\"t.stl\" scale=\"1 0 1\"/>");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().ToString().find("r.urdf:3: error: link base_link: <visual> mesh 't.stl' has "
                                      "scale with a part that is not positive"),
            std::string::npos)
      << r.error().ToString();
}

TEST(MeshReader, ACollisionMeshIsStillRefusedNamingTheLink) {
  testing::TempDir dir;
  WriteTetraStl(dir.path() / "t.stl");
  std::string u = testing::SimpleUrdf();
  const std::string box = "<box size=\"0.2 0.15 0.05\"/>";
  u.replace(u.find(box), box.size(), "<mesh filename=\"t.stl\"/>");
  std::ofstream(dir.path() / "c.urdf") << u;
  auto r = ReadUrdfFile((dir.path() / "c.urdf").string(), "c.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().ToString().rfind("c.urdf:3: error: link base_link: <collision> uses a mesh; "
                                       "collision shapes must be boxes, cylinders or spheres",
                                       0),
            0u)
      << r.error().ToString();
}

// the committed description-package robot: its meshes are what scripts/make-burger-meshes.py
// says they are (a 138 x 140 x 160 mm body with a 40 mm lidar, 33 mm tyres 18 mm wide)
TEST(MeshReader, TheBurgerDescriptionPackageLoadsItsMeshes) {
  const fs::path urdf = testing::SourceDir() / "models/burger_description/urdf/burger.urdf";
  auto r = ReadUrdfFile(urdf.string(), "burger.urdf");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const model::Geometry& body = r->links[0].visuals.at(0).geometry;
  ASSERT_EQ(body.type, model::GeometryType::kMesh);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (int k = 0; k < body.mesh->vertex_count(); ++k) {
    const Eigen::Vector3f p(body.mesh->positions[3 * k], body.mesh->positions[3 * k + 1],
                            body.mesh->positions[3 * k + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(lo.x(), -69, 1e-4);
  EXPECT_NEAR(hi.y(), 70, 1e-4);
  EXPECT_NEAR(lo.z(), -80, 1e-4);
  EXPECT_NEAR(hi.z(), 120, 1e-4);
  EXPECT_GT(SignedVolume(*body.mesh), 0.0);
  // both tyres share one read of tire.obj
  const int left = r->FindLink("wheel_left_link"), right = r->FindLink("wheel_right_link");
  EXPECT_EQ(r->links[left].visuals.at(0).geometry.mesh,
            r->links[right].visuals.at(0).geometry.mesh);
  EXPECT_GT(SignedVolume(*r->links[left].visuals[0].geometry.mesh), 0.0);
}

}  // namespace
}  // namespace tocsim::io
