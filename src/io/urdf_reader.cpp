#include "io/urdf_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "io/mesh_reader.h"
#include "io/text_file.h"
#include "io/urdf_checks.h"

namespace tocsim::io {
namespace {

using core::BadInput;
using model::Geometry;
using model::GeometryType;
using model::JointType;

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// what tinyxml tells us that urdfdom does not: element lines and <contact> friction
struct XmlFacts {
  std::map<std::string, int> link_line, joint_line;
  std::map<std::string, model::ContactFriction> contact;
};

std::optional<double> ChildValue(const TiXmlElement* parent, const char* name) {
  const TiXmlElement* e = parent->FirstChildElement(name);
  if (e == nullptr) return std::nullopt;
  double v = 0.0;
  if (e->QueryDoubleAttribute("value", &v) != TIXML_SUCCESS) return std::nullopt;
  return v;
}

core::Result<XmlFacts> ScanXml(const std::string& xml, const std::string& file) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    return BadInput(file, doc.ErrorRow(), "", std::string("malformed XML: ") + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return BadInput(file, 1, "", "no <robot> element: not a URDF file");
  if (auto s = CheckUrdfValues(*robot, file); !s) return s.error();
  XmlFacts facts;
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (name == nullptr) continue;
    const std::string tag = e->Value();
    if (tag == "link") {
      facts.link_line[name] = e->Row();
      if (const TiXmlElement* c = e->FirstChildElement("contact")) {
        model::ContactFriction f;
        f.lateral = ChildValue(c, "lateral_friction");
        f.rolling = ChildValue(c, "rolling_friction");
        f.spinning = ChildValue(c, "spinning_friction");
        facts.contact[name] = f;
      }
    } else if (tag == "joint") {
      facts.joint_line[name] = e->Row();
    }
  }
  return facts;
}

// where a URDF's mesh files are and the ones already read (a mesh used twice is read once)
struct MeshContext {
  std::string urdf_path;  ///< the URDF's own path: mesh paths are relative to its folder
  std::map<std::string, std::shared_ptr<const model::TriangleMesh>> read;
};

// a visual `<mesh>`: the file resolved and read, with its scale
core::Result<Geometry> ToMeshGeometry(const urdf::Mesh& m, const std::string& file, int line,
                                      const std::string& link, MeshContext* meshes) {
  Geometry out;
  out.type = GeometryType::kMesh;
  out.mesh_uri = m.filename;
  out.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
  if (!(out.mesh_scale.array() > 0.0).all() || !out.mesh_scale.allFinite()) {
    return BadInput(
        file, line, "link " + link,
        "<visual> mesh '" + m.filename + "' has scale with a part that is not positive");
  }
  auto path = ResolveMeshUri(m.filename, meshes->urdf_path, file, line, link);
  if (!path) return path.error();
  out.mesh_path = *path;
  auto& cached = meshes->read[*path];
  if (!cached) {
    auto mesh = ReadMeshFile(*path, file, line, link);
    if (!mesh) return mesh.error();
    cached = *mesh;
  }
  out.mesh = cached;
  return out;
}

// `meshes` null: a collision shape, where a mesh is refused
core::Result<Geometry> ToGeometry(const urdf::GeometrySharedPtr& g, const std::string& file,
                                  int line, const std::string& link, const char* what,
                                  MeshContext* meshes) {
  Geometry out;
  if (!g) return BadInput(file, line, "link " + link, std::string(what) + " has no geometry");
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      out.type = GeometryType::kBox;
      out.box_size_m = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      out.type = GeometryType::kCylinder;
      out.radius_m = c.radius;
      out.length_m = c.length;
      break;
    }
    case urdf::Geometry::SPHERE: {
      out.type = GeometryType::kSphere;
      out.radius_m = static_cast<const urdf::Sphere&>(*g).radius;
      break;
    }
    case urdf::Geometry::MESH:
      if (meshes != nullptr) {
        return ToMeshGeometry(static_cast<const urdf::Mesh&>(*g), file, line, link, meshes);
      }
      return BadInput(file, line, "link " + link,
                      std::string(what) +
                          " uses a mesh; collision shapes must be boxes, cylinders or spheres "
                          "(a <visual> may be a mesh: keep the mesh there and give the "
                          "<collision> primitives)");
    default:
      return BadInput(file, line, "link " + link,
                      std::string(what) + " has a geometry type tocsim does not know");
  }
  return out;
}

bool Contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

int LineOf(const std::map<std::string, int>& lines, const std::string& name) {
  auto it = lines.find(name);
  return it == lines.end() ? 0 : it->second;
}

// urdfdom's model of the text; it goes on after an error with a half-parsed element, so any error
// it reports fails the load
core::Result<urdf::ModelInterfaceSharedPtr> ParseWithUrdfdom(const std::string& xml,
                                                             const std::string& file,
                                                             const XmlFacts& facts) {
  urdf::ModelInterfaceSharedPtr urdf;
  const std::string urdfdom_error = CaptureUrdfdomErrors([&] { urdf = urdf::parseURDF(xml); });
  if (!urdfdom_error.empty()) {
    int line = 0;
    const std::size_t open = urdfdom_error.find('['), close = urdfdom_error.find(']', open);
    if (open != std::string::npos && close != std::string::npos) {
      const std::string name = urdfdom_error.substr(open + 1, close - open - 1);
      line = LineOf(facts.link_line, name) > 0 ? LineOf(facts.link_line, name)
                                               : LineOf(facts.joint_line, name);
    }
    return BadInput(file, line, "", "urdfdom: " + urdfdom_error);
  }
  if (!urdf || !urdf->getRoot()) {
    return BadInput(file, 0, "",
                    "urdfdom rejected the robot (its message is printed above): check that every "
                    "link and joint has a name, joints name existing parent and child links, and "
                    "the links form one tree");
  }
  return urdf;
}

// links in tree order (parents first), by depth-first walk from the root
std::vector<urdf::LinkConstSharedPtr> TreeOrder(const urdf::LinkConstSharedPtr& root) {
  std::vector<urdf::LinkConstSharedPtr> order;
  std::vector<urdf::LinkConstSharedPtr> stack{root};
  while (!stack.empty()) {
    urdf::LinkConstSharedPtr l = stack.back();
    stack.pop_back();
    order.push_back(l);
    for (auto it = l->child_links.rbegin(); it != l->child_links.rend(); ++it) stack.push_back(*it);
  }
  return order;
}

// mass, centre of mass and inertia tensor, when the link has an <inertial>
core::Status ReadInertial(const urdf::Link& ul, const std::string& file, model::Link* link) {
  if (!ul.inertial) return core::Ok{};
  const urdf::Inertial& in = *ul.inertial;
  if (!(in.mass > 0.0) || !std::isfinite(in.mass)) {
    return BadInput(file, link->line, "link " + link->name,
                    "mass " + std::to_string(in.mass) + " kg: a link's mass must be positive");
  }
  link->mass_kg = in.mass;
  link->X_LI = ToIsometry(in.origin);
  link->inertia_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(link->inertia_I);
  if (eig.eigenvalues().minCoeff() < -1e-12) {
    return BadInput(file, link->line, "link " + link->name,
                    "inertia tensor is not positive semi-definite");
  }
  return core::Ok{};
}

// the link's <collision> and <visual> shapes, the visuals with their material's colour
core::Status ReadShapes(const urdf::Link& ul, const urdf::ModelInterface& urdf,
                        const std::string& file, MeshContext* meshes, model::Link* link) {
  for (const auto& uc : ul.collision_array) {
    model::Collision c;
    c.X_LG = ToIsometry(uc->origin);
    auto g = ToGeometry(uc->geometry, file, link->line, link->name, "<collision>", nullptr);
    if (!g) return g.error();
    c.geometry = *g;
    link->collisions.push_back(c);
  }
  for (const auto& uv : ul.visual_array) {
    model::Visual v;
    v.X_LG = ToIsometry(uv->origin);
    auto g = ToGeometry(uv->geometry, file, link->line, link->name, "<visual>", meshes);
    if (!g) return g.error();
    v.geometry = *g;
    urdf::MaterialSharedPtr mat = uv->material;
    if (!mat && !uv->material_name.empty()) mat = urdf.getMaterial(uv->material_name);
    if (mat) v.rgba = Eigen::Vector4d(mat->color.r, mat->color.g, mat->color.b, mat->color.a);
    link->visuals.push_back(v);
  }
  return core::Ok{};
}

core::Status ReadLinks(const std::vector<urdf::LinkConstSharedPtr>& order,
                       const urdf::ModelInterface& urdf, const XmlFacts& facts,
                       const std::string& file, const std::string& urdf_path,
                       model::RobotDescription* robot) {
  MeshContext meshes{urdf_path, {}};
  for (const auto& ul : order) {
    model::Link link;
    link.name = ul->name;
    link.line = LineOf(facts.link_line, ul->name);
    if (auto s = ReadInertial(*ul, file, &link); !s) return s;
    if (auto s = ReadShapes(*ul, urdf, file, &meshes, &link); !s) return s;
    if (auto it = facts.contact.find(link.name); it != facts.contact.end())
      link.contact = it->second;
    robot->links.push_back(std::move(link));
  }
  return core::Ok{};
}

// the joint above link li: its frames, and a type a diff-drive robot may have
core::Result<model::Joint> ReadJoint(const urdf::Joint& uj, std::size_t li, const XmlFacts& facts,
                                     const std::string& file,
                                     const model::RobotDescription& robot) {
  model::Joint j;
  j.name = uj.name;
  j.line = LineOf(facts.joint_line, uj.name);
  j.parent_link = robot.FindLink(uj.parent_link_name);
  j.child_link = static_cast<int>(li);
  j.X_PJ = ToIsometry(uj.parent_to_joint_origin_transform);
  j.axis_J = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z);
  switch (uj.type) {
    case urdf::Joint::FIXED:
      j.type = JointType::kFixed;
      break;
    case urdf::Joint::CONTINUOUS:
      j.type = JointType::kContinuous;
      break;
    case urdf::Joint::REVOLUTE:
      j.type = JointType::kRevolute;
      break;
    default:
      return BadInput(file, j.line, "joint " + j.name,
                      "only fixed, continuous and revolute joints are supported in a "
                      "diff-drive robot");
  }
  if (j.type != JointType::kFixed) {
    if (!(j.axis_J.norm() > 1e-9)) {
      return BadInput(file, j.line, "joint " + j.name, "joint axis is zero");
    }
    j.axis_J.normalize();
    if (robot.links[li].mass_kg <= 0.0) {
      return BadInput(file, robot.links[li].line, "link " + robot.links[li].name,
                      "a link on a moving joint needs an <inertial> with a positive mass");
    }
  }
  if (uj.limits) {
    j.lower = uj.limits->lower;
    j.upper = uj.limits->upper;
  }
  return j;
}

// a link whose mass is a negligible share of the robot's: Bullet keeps it as an almost massless
// body that a torque cannot turn sensibly (a 1e-30 kg wheel loads, never turns under 5 N m, and
// the run "succeeds"), so it is refused rather than simulated
constexpr double kNegligibleMassShare = 1e-6;
core::Status CheckNegligibleMasses(const std::string& file, const model::RobotDescription& robot) {
  double total = 0.0;
  for (const model::Link& l : robot.links) total += std::max(0.0, l.mass_kg);
  for (const model::Link& l : robot.links) {
    if (l.mass_kg > 0.0 && l.mass_kg < kNegligibleMassShare * total) {
      std::ostringstream msg;
      msg << "mass " << l.mass_kg << " kg is negligible against the robot's " << total
          << " kg (under " << kNegligibleMassShare
          << " of it): the rigid-body solver cannot drive it; give the link its real mass, or "
             "no <inertial> on a fixed link";
      return BadInput(file, l.line, "link " + l.name, msg.str());
    }
  }
  return core::Ok{};
}

// joints, indexed by child link; X_BL_zero accumulated down the tree
core::Status ReadJoints(const std::vector<urdf::LinkConstSharedPtr>& order, const XmlFacts& facts,
                        const std::string& file, model::RobotDescription* robot) {
  robot->X_BL_zero.assign(robot->links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t li = 1; li < order.size(); ++li) {
    auto j = ReadJoint(*order[li]->parent_joint, li, facts, file, *robot);
    if (!j) return j.error();
    robot->links[li].parent_joint = static_cast<int>(robot->joints.size());
    robot->X_BL_zero[li] = robot->X_BL_zero[j->parent_link] * j->X_PJ;
    robot->joints.push_back(*j);
  }
  if (robot->links[0].mass_kg <= 0.0) {
    return BadInput(file, robot->links[0].line, "link " + robot->links[0].name,
                    "the base link needs an <inertial> with a positive mass");
  }
  return CheckNegligibleMasses(file, *robot);
}

// one wheel joint: by the name the world gives, else by "left" / "right" in the name
core::Result<int> ResolveWheel(const model::RobotDescription& robot, const std::string& wanted,
                               const char* side, const std::string& file) {
  int out = -1;
  if (!wanted.empty()) {
    const int k = robot.FindJoint(wanted);
    if (k < 0) {
      return BadInput(file, 0, "wheels." + std::string(side) + "_joint",
                      "the URDF has no joint named '" + wanted + "'");
    }
    out = k;
  } else {
    std::vector<int> found;
    for (std::size_t k = 0; k < robot.joints.size(); ++k) {
      if (robot.joints[k].type == JointType::kContinuous && Contains(robot.joints[k].name, side)) {
        found.push_back(static_cast<int>(k));
      }
    }
    if (found.size() != 1) {
      return BadInput(file, 0, "",
                      "cannot find the " + std::string(side) +
                          " wheel joint: expected exactly one "
                          "continuous joint whose name contains '" +
                          side + "', found " + std::to_string(found.size()) +
                          " (name them in the world: wheels: {left_joint: .., right_joint: ..})");
    }
    out = found[0];
  }
  const model::Joint& j = robot.joints[out];
  if (j.type != JointType::kContinuous && j.type != JointType::kRevolute) {
    return BadInput(file, j.line, "joint " + j.name, "a wheel joint must be continuous");
  }
  return out;
}

core::Status ResolveWheels(const std::string& left_joint, const std::string& right_joint,
                           const std::string& file, model::RobotDescription* robot) {
  auto left = ResolveWheel(*robot, left_joint, "left", file);
  if (!left) return left.error();
  robot->left_wheel_joint = *left;
  auto right = ResolveWheel(*robot, right_joint, "right", file);
  if (!right) return right.error();
  robot->right_wheel_joint = *right;
  if (robot->left_wheel_joint == robot->right_wheel_joint) {
    return BadInput(file, robot->joints[robot->left_wheel_joint].line, "",
                    "the left and right wheel joints are the same joint");
  }
  return core::Ok{};
}

// forward sign: a rotation +w about axis a (base frame) at radius r above the contact moves
// the wheel centre at w (a x z) r, whose forward (+x) part is w a_y r
core::Status WheelSigns(const std::string& file, model::RobotDescription* robot) {
  for (int side = 0; side < 2; ++side) {
    const int k = side == 0 ? robot->left_wheel_joint : robot->right_wheel_joint;
    const model::Joint& j = robot->joints[k];
    const Eigen::Vector3d a_B = (robot->X_BL_zero[j.parent_link] * j.X_PJ).linear() * j.axis_J;
    if (std::abs(a_B.y()) < 0.9) {
      return BadInput(
          file, j.line, "joint " + j.name,
          "a wheel axis must point sideways (along the base link's y axis); in the base "
          "frame it is (" +
              std::to_string(a_B.x()) + ", " + std::to_string(a_B.y()) + ", " +
              std::to_string(a_B.z()) + ")");
    }
    (side == 0 ? robot->left_sign : robot->right_sign) = a_B.y() > 0 ? 1.0 : -1.0;
  }
  return core::Ok{};
}

// the robot in `xml`, whose meshes are found relative to `path`
core::Result<model::RobotDescription> ParseUrdfAt(const std::string& xml, const std::string& path,
                                                  const std::string& display_path,
                                                  const std::string& left_joint,
                                                  const std::string& right_joint) {
  const std::string& file = display_path;
  // the text itself: UTF-8, no DTD, bounded nesting (io/text_file.h)
  if (auto s = CheckUtf8(xml, file); !s) return s.error();
  if (auto s = CheckXmlShape(xml, file); !s) return s.error();
  auto facts = ScanXml(xml, file);
  if (!facts) return facts.error();
  auto urdf = ParseWithUrdfdom(xml, file, *facts);
  if (!urdf) return urdf.error();

  model::RobotDescription robot;
  robot.name = (*urdf)->getName();
  robot.file = file;
  const std::vector<urdf::LinkConstSharedPtr> order = TreeOrder((*urdf)->getRoot());
  if (auto s = ReadLinks(order, **urdf, *facts, file, path, &robot); !s) return s.error();
  if (auto s = ReadJoints(order, *facts, file, &robot); !s) return s.error();
  if (auto s = ResolveWheels(left_joint, right_joint, file, &robot); !s) return s.error();
  if (auto s = WheelSigns(file, &robot); !s) return s.error();
  if (auto s = CheckDiffDriveGeometry(robot, file); !s) return s.error();
  return robot;
}

}  // namespace

core::Result<model::RobotDescription> ParseUrdf(const std::string& xml,
                                                const std::string& display_path,
                                                const std::string& left_joint,
                                                const std::string& right_joint) {
  return ParseUrdfAt(xml, display_path, display_path, left_joint, right_joint);
}

core::Result<model::RobotDescription> ReadUrdfFile(const std::string& path,
                                                   const std::string& display_path,
                                                   const std::string& left_joint,
                                                   const std::string& right_joint) {
  auto text = ReadInputFile(path, display_path, "URDF");
  if (!text) return text.error();
  return ParseUrdfAt(*text, path, display_path, left_joint, right_joint);
}

}  // namespace tocsim::io
