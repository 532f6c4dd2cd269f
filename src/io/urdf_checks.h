#pragma once
/// \file Checks on URDF values as written, before urdfdom reads them: urdfdom parses `nan`, `inf`
/// and `1e400` without complaint or drops a half-read element, so every number the reader uses is
/// checked here against its element's line. Private to src/io (tinyxml types).

#include <functional>
#include <string>

#include "core/diagnostic.h"

class TiXmlElement;

namespace tocsim::io {

/// Fails with `file:line: error: link NAME: ...` (or `joint NAME`) on: a mass that is not a
/// positive finite number; an inertia entry that is not finite; an inertia tensor that is all zero
/// or whose principal moments break the triangle inequality; a box, cylinder or sphere dimension
/// that is not positive and finite; an origin, axis or `<contact>` friction that is not finite (or
/// negative); a link that is the child of two joints.
core::Status CheckUrdfValues(const TiXmlElement& robot, const std::string& file);

/// Runs `parse` with urdfdom's console output captured; returns the first error urdfdom reported
/// (it goes on after an error with a half-parsed element) or an empty string. Thread-safe.
std::string CaptureUrdfdomErrors(const std::function<void()>& parse);

}  // namespace tocsim::io
