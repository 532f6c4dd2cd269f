#pragma once
/// \file URDF to RobotDescription (urdfdom for the model, tinyxml for line numbers and the
/// `<contact>` block that urdfdom skips). The only code that sees urdfdom.

#include <string>

#include "core/diagnostic.h"
#include "model/robot_description.h"

namespace tocsim::io {

/// Reads the URDF at `path`. `display_path` names the file in diagnostics. `left_joint` and
/// `right_joint` name the wheel joints; when empty, the continuous joints whose names contain
/// "left" and "right" are used. Fails with file:line diagnostics on XML errors, meshes, missing or
/// non-positive masses, unsupported joints, collision meshes, visual meshes that cannot be found or
/// read (io/mesh_reader.h), and unresolvable wheels.
core::Result<model::RobotDescription> ReadUrdfFile(const std::string& path,
                                                   const std::string& display_path,
                                                   const std::string& left_joint = "",
                                                   const std::string& right_joint = "");

/// As ReadUrdfFile, from XML text in memory.
core::Result<model::RobotDescription> ParseUrdf(const std::string& xml,
                                                const std::string& display_path,
                                                const std::string& left_joint = "",
                                                const std::string& right_joint = "");

}  // namespace tocsim::io
