#pragma once
/// \file Checks on URDF values as written, before urdfdom reads them: urdfdom parses `nan`, `inf`
/// and `1e400` without complaint or drops a half-read element, so every number the reader uses is
/// checked here against its element's line. Private to src/io (tinyxml types).

#include <functional>
#include <string>

#include "core/diagnostic.h"

class TiXmlElement;

namespace tocsim::model {
struct RobotDescription;
}

namespace tocsim::io {

/// Fails with `file:line: error: link NAME: ...` (or `joint NAME`) on: a mass that is not a
/// positive finite number; an inertia entry that is not finite; an inertia tensor that is all zero
/// or whose principal moments break the triangle inequality; a box, cylinder or sphere dimension
/// that is not positive and finite; an origin, axis or `<contact>` friction that is not finite (or
/// negative); a link that is the child of two joints.
core::Status CheckUrdfValues(const TiXmlElement& robot, const std::string& file);

/// The largest angle between a wheel axis and the base link's y axis (degrees), and the largest
/// offset of one wheel centre from the other's axle, as a fraction of the wheel separation.
constexpr double kMaxWheelAxisTilt_deg = 1.0;
constexpr double kMaxAxleOffset = 0.01;

/// Fails with `file:line: error: joint NAME: ...` unless the two wheel joints make the paper's
/// differential drive: the left joint on the +y side of the right one, both axes within
/// kMaxWheelAxisTilt_deg of the base y axis (no toe-in, no camber), and the wheel centres on one
/// axle (neither ahead of nor above the other by more than kMaxAxleOffset of the separation). A
/// robot that breaks them would get a b of half the diagonal, or turn the opposite way on Bullet.
core::Status CheckDiffDriveGeometry(const model::RobotDescription& robot, const std::string& file);

/// Runs `parse` with urdfdom's console output captured; returns the first error urdfdom reported
/// (it goes on after an error with a half-parsed element) or an empty string. Thread-safe.
std::string CaptureUrdfdomErrors(const std::function<void()>& parse);

}  // namespace tocsim::io
