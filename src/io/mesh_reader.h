#pragma once
/// \file Visual meshes of a URDF: where a `<mesh filename>` points and its triangles (Debian's
/// assimp reads STL, OBJ, DAE and the other formats it knows). The only code that sees assimp.

#include <memory>
#include <string>

#include "core/diagnostic.h"
#include "model/robot_description.h"

namespace tocsim::io {

/// Where a mesh URI in the URDF at `urdf_path` points, as ROS tools resolve it:
/// - `package://PKG/REST`: PKG found on `ROS_PACKAGE_PATH` (folders holding packages, or packages
///   themselves), then under each `AMENT_PREFIX_PATH` prefix's `share/`, then as a folder named
///   PKG that holds the URDF or one of its parents, or a sibling of one of those;
/// - `file:///ABS`: that path;
/// - anything else: a path relative to the URDF's folder.
/// Fails (bad input at `urdf_file:line`, naming `link`) when no file is found.
core::Result<std::string> ResolveMeshUri(const std::string& uri, const std::string& urdf_path,
                                         const std::string& urdf_file, int line,
                                         const std::string& link);

/// The triangles of the mesh file at `path` (every mesh in the file, with its node transforms
/// applied; a Collada file's up axis is kept as written and its unit applied, as ROS does). Fails
/// (bad input at `urdf_file:line`, naming `link` and the file) when assimp cannot read it or it has
/// no triangles.
core::Result<std::shared_ptr<const model::TriangleMesh>> ReadMeshFile(const std::string& path,
                                                                      const std::string& urdf_file,
                                                                      int line,
                                                                      const std::string& link);

}  // namespace tocsim::io
