#include "io/urdf_checks.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml.h>

#include "model/robot_description.h"

namespace tocsim::io {
namespace {

using core::BadInput;

// principal moments may break the triangle inequality by rounding only
constexpr double kTriangleSlack = 1e-9;

// whitespace-separated numbers, all of them finite; nullopt on anything else
std::optional<std::vector<double>> Numbers(const char* text, std::size_t count) {
  if (text == nullptr) return std::nullopt;
  std::istringstream in(text);
  std::vector<double> out;
  std::string word;
  while (in >> word) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
      return std::nullopt;
    }
    out.push_back(v);
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

// appends to a named string: GCC 12 reports a false -Wrestrict (bug 105329) for
// "literal" + std::string&& once operator+ is inlined
std::string Quoted(const char* text) {
  if (text == nullptr) return "(missing)";
  std::string quoted(1, '\'');
  quoted += text;
  quoted += '\'';
  return quoted;
}

class Checker {
 public:
  Checker(std::string file) : file_(std::move(file)) {}
  bool failed() const { return error_.has_value(); }
  const core::Diagnostic& error() const { return *error_; }

  void Fail(const TiXmlElement& at, const std::string& owner, const std::string& msg) {
    if (!error_) error_ = BadInput(file_, at.Row(), owner, msg);
  }

  // an optional attribute of `count` finite numbers; `positive`: each > 0
  void Attribute(const TiXmlElement& e, const char* attr, std::size_t count, bool positive,
                 bool required, const std::string& owner) {
    const char* text = e.Attribute(attr);
    if (text == nullptr && !required) return;
    const auto v = Numbers(text, count);
    bool ok = v.has_value();
    for (std::size_t k = 0; ok && positive && k < count; ++k) ok = (*v)[k] > 0.0;
    if (!ok) {
      std::string message = "<";  // appended, not "literal" + std::string&& (see Quoted)
      message += e.Value();
      message += "> ";
      message += attr;
      message += ' ';
      message += Quoted(text);
      message += ": expected ";
      message += count == 1 ? std::string("a ") : std::to_string(count) + " ";
      message += positive ? "positive finite number" : "finite number";
      message += count == 1 ? "" : "s";
      Fail(e, owner, message);
    }
  }

  void Origin(const TiXmlElement& parent, const std::string& owner) {
    if (const TiXmlElement* o = parent.FirstChildElement("origin")) {
      Attribute(*o, "xyz", 3, false, false, owner);
      Attribute(*o, "rpy", 3, false, false, owner);
    }
  }

  void Inertial(const TiXmlElement& link, const TiXmlElement& in, const std::string& owner) {
    Origin(in, owner);
    if (const TiXmlElement* m = in.FirstChildElement("mass")) {
      const char* text = m->Attribute("value");
      const auto v = Numbers(text, 1);
      if (!v || !((*v)[0] > 0.0)) {
        Fail(link, owner,
             "mass " + std::string(text ? text : "(missing)") +
                 " kg: a link's mass must be a positive finite number (<inertial><mass value>)");
        return;
      }
    }
    const TiXmlElement* t = in.FirstChildElement("inertia");
    if (t == nullptr) return;
    const char* names[] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
    double I[6] = {};
    for (int k = 0; k < 6; ++k) {
      const auto v = Numbers(t->Attribute(names[k]), 1);
      if (!v) {
        Fail(*t, owner,
             std::string("<inertia> ") + names[k] + " " + Quoted(t->Attribute(names[k])) +
                 ": expected a finite number (kg m^2)");
        return;
      }
      I[k] = (*v)[0];
    }
    Eigen::Matrix3d M;
    M << I[0], I[1], I[2], I[1], I[3], I[4], I[2], I[4], I[5];
    Tensor(*t, M, owner);
  }

  // a rigid body's principal moments are >= 0, not all zero, and each at most the sum of the others
  void Tensor(const TiXmlElement& t, const Eigen::Matrix3d& M, const std::string& owner) {
    if (M.cwiseAbs().maxCoeff() == 0.0) {
      Fail(t, owner, "<inertia> is all zero: a link with mass needs positive moments of inertia");
      return;
    }
    const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues();
    const double scale = p.cwiseAbs().maxCoeff();
    if (p.minCoeff() < -kTriangleSlack * scale) return;  // the reader reports "not PSD"
    for (int k = 0; k < 3; ++k) {
      if (p[k] > p[(k + 1) % 3] + p[(k + 2) % 3] + kTriangleSlack * scale) {
        std::ostringstream msg;
        msg << "<inertia> has principal moments " << p[0] << ", " << p[1] << ", " << p[2]
            << " kg m^2: one exceeds the sum of the other two, which no rigid body can have "
               "(triangle inequality)";
        Fail(t, owner, msg.str());
        return;
      }
    }
  }

  void Geometry(const TiXmlElement& holder, const std::string& owner) {
    const TiXmlElement* g = holder.FirstChildElement("geometry");
    if (g == nullptr) return;
    for (const TiXmlElement* s = g->FirstChildElement(); s; s = s->NextSiblingElement()) {
      const std::string type = s->Value();
      if (type == "box") {
        Attribute(*s, "size", 3, true, true, owner);
      } else if (type == "cylinder") {
        Attribute(*s, "radius", 1, true, true, owner);
        Attribute(*s, "length", 1, true, true, owner);
      } else if (type == "sphere") {
        Attribute(*s, "radius", 1, true, true, owner);
      }
    }
  }

  void Contact(const TiXmlElement& c, const std::string& owner) {
    for (const char* name : {"lateral_friction", "rolling_friction", "spinning_friction"}) {
      const TiXmlElement* e = c.FirstChildElement(name);
      if (e == nullptr) continue;
      const auto v = Numbers(e->Attribute("value"), 1);
      if (!v || (*v)[0] < 0.0) {
        Fail(*e, owner,
             "<contact><" + std::string(name) + "> value " + Quoted(e->Attribute("value")) +
                 ": a friction coefficient is a finite number >= 0");
      }
    }
  }

  void Link(const TiXmlElement& link, const std::string& name) {
    const std::string owner = "link " + name;
    if (const TiXmlElement* in = link.FirstChildElement("inertial")) Inertial(link, *in, owner);
    for (const char* tag : {"collision", "visual"}) {
      for (const TiXmlElement* e = link.FirstChildElement(tag); e; e = e->NextSiblingElement(tag)) {
        Origin(*e, owner);
        Geometry(*e, owner);
      }
    }
    if (const TiXmlElement* c = link.FirstChildElement("contact")) Contact(*c, owner);
  }

  void Joint(const TiXmlElement& joint, const std::string& name) {
    const std::string owner = "joint " + name;
    Origin(joint, owner);
    if (const TiXmlElement* a = joint.FirstChildElement("axis"))
      Attribute(*a, "xyz", 3, false, false, owner);
    const TiXmlElement* child = joint.FirstChildElement("child");
    const char* link = child ? child->Attribute("link") : nullptr;
    if (link == nullptr) return;
    auto [it, fresh] = parent_joint_.emplace(link, name);
    if (!fresh) {
      Fail(joint, owner,
           "link " + std::string(link) + " is already the child of joint " + it->second +
               ": a link has at most one parent joint (the links must form a tree)");
    }
  }

 private:
  std::string file_;
  std::optional<core::Diagnostic> error_;
  std::map<std::string, std::string> parent_joint_;  // child link -> the joint that holds it
};

/// Keeps urdfdom's errors instead of printing them.
class Capture final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};

}  // namespace

core::Status CheckUrdfValues(const TiXmlElement& robot, const std::string& file) {
  Checker check(file);
  for (const TiXmlElement* e = robot.FirstChildElement(); e && !check.failed();
       e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    const std::string tag = e->Value();
    if (tag == "link") check.Link(*e, name ? name : "(unnamed)");
    if (tag == "joint") check.Joint(*e, name ? name : "(unnamed)");
  }
  if (check.failed()) return check.error();
  return core::Ok{};
}

core::Status CheckDiffDriveGeometry(const model::RobotDescription& robot, const std::string& file) {
  const model::Joint& jl = robot.joints[robot.left_wheel_joint];
  const model::Joint& jr = robot.joints[robot.right_wheel_joint];
  const auto centre = [&](const model::Joint& j) {
    return Eigen::Vector3d((robot.X_BL_zero[j.parent_link] * j.X_PJ).translation());
  };
  const auto axis = [&](const model::Joint& j) {
    return Eigen::Vector3d((robot.X_BL_zero[j.parent_link] * j.X_PJ).linear() * j.axis_J);
  };
  const auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.4g", v);
    return std::string(buf);
  };
  const Eigen::Vector3d p_L = centre(jl), p_R = centre(jr);
  if (!(p_L.y() > p_R.y())) {
    return core::BadInput(file, jl.line, "joint " + jl.name,
                          "the left wheel joint is not on the left: at y = " + num(p_L.y()) +
                              " m against " + num(p_R.y()) + " m for the right one, " + jr.name +
                              " (the base link's y axis points left; swap wheels.left_joint and "
                              "wheels.right_joint)");
  }
  for (const model::Joint* j : {&jl, &jr}) {
    const Eigen::Vector3d a = axis(*j).normalized();
    const double tilt_deg = std::acos(std::min(1.0, std::abs(a.y()))) * 180.0 / M_PI;
    if (tilt_deg > kMaxWheelAxisTilt_deg) {
      return core::BadInput(
          file, j->line, "joint " + j->name,
          "the wheel axis is " + num(tilt_deg) +
              " degrees off the base link's y axis (toe-in or camber); the two wheels of a "
              "differential drive turn about one sideways axle (at most " +
              num(kMaxWheelAxisTilt_deg) + " degrees off)");
    }
  }
  const Eigen::Vector3d d = p_L - p_R;
  const double limit = kMaxAxleOffset * d.norm();
  for (const auto& [offset, what] : {std::pair{d.x(), "ahead of"}, std::pair{d.z(), "above"}}) {
    if (std::abs(offset) > limit) {
      const model::Joint& first = offset > 0 ? jl : jr;
      const model::Joint& second = offset > 0 ? jr : jl;
      return core::BadInput(
          file, first.line, "joint " + first.name,
          "the wheels are not on one axle: " + first.name + " is " + num(std::abs(offset)) + " m " +
              what + " " + second.name + " (at most " + num(limit) +
              " m, 1 % of their separation, for the paper's differential drive); the half track "
              "b would be half the diagonal between them");
    }
  }
  return core::Ok{};
}

std::string CaptureUrdfdomErrors(const std::function<void()>& parse) {
  // console_bridge has one global handler: one capture at a time
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  Capture capture;
  console_bridge::useOutputHandler(&capture);
  try {
    parse();
  } catch (...) {
    console_bridge::restorePreviousOutputHandler();
    throw;
  }
  console_bridge::restorePreviousOutputHandler();
  return capture.first_error;
}

}  // namespace tocsim::io
