#include "io/mesh_reader.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace tocsim::io {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> SplitPathList(const char* value) {
  std::vector<fs::path> out;
  if (value == nullptr) return out;
  std::stringstream ss(value);
  std::string item;
  while (std::getline(ss, item, ':')) {
    if (!item.empty()) out.emplace_back(item);
  }
  return out;
}

bool IsFolder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// the folder of package `pkg`, or empty
fs::path FindPackage(const std::string& pkg, const fs::path& urdf_dir) {
  for (const fs::path& root : SplitPathList(std::getenv("ROS_PACKAGE_PATH"))) {
    if (root.filename() == pkg && IsFolder(root)) return root;
    if (IsFolder(root / pkg)) return root / pkg;
  }
  for (const fs::path& prefix : SplitPathList(std::getenv("AMENT_PREFIX_PATH"))) {
    if (IsFolder(prefix / "share" / pkg)) return prefix / "share" / pkg;
  }
  // a package checked out beside the robot: the URDF's folder or a parent named PKG, or a sibling
  std::error_code ec;
  for (fs::path dir = fs::absolute(urdf_dir, ec); !dir.empty(); dir = dir.parent_path()) {
    if (dir.filename() == pkg) return dir;
    if (IsFolder(dir / pkg)) return dir / pkg;
    if (dir == dir.parent_path()) break;
  }
  return {};
}

core::Diagnostic Bad(const std::string& urdf_file, int line, const std::string& link,
                     const std::string& what) {
  return core::BadInput(urdf_file, line, "link " + link, what);
}

}  // namespace

core::Result<std::string> ResolveMeshUri(const std::string& uri, const std::string& urdf_path,
                                         const std::string& urdf_file, int line,
                                         const std::string& link) {
  const fs::path urdf_dir = fs::path(urdf_path).parent_path();
  fs::path path;
  const std::string kPackage = "package://", kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const std::size_t slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash);
    if (pkg.empty() || slash == std::string::npos) {
      return Bad(urdf_file, line, link,
                 "mesh filename '" + uri + "' is not package://PACKAGE/PATH");
    }
    const fs::path root = FindPackage(pkg, urdf_dir);
    if (root.empty()) {
      return Bad(urdf_file, line, link,
                 "mesh '" + uri + "': package '" + pkg +
                     "' not found on ROS_PACKAGE_PATH, under AMENT_PREFIX_PATH's share/, or as a "
                     "folder beside the URDF (set ROS_PACKAGE_PATH to the folder that holds it)");
    }
    path = root / rest.substr(slash + 1);
  } else if (uri.rfind(kFile, 0) == 0) {
    path = uri.substr(kFile.size());
  } else {
    path = fs::path(uri).is_absolute() ? fs::path(uri) : urdf_dir / uri;
  }
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return Bad(urdf_file, line, link,
               "mesh '" + uri + "': no such file " + path.lexically_normal().string());
  }
  return path.lexically_normal().string();
}

core::Result<std::shared_ptr<const model::TriangleMesh>> ReadMeshFile(const std::string& path,
                                                                      const std::string& urdf_file,
                                                                      int line,
                                                                      const std::string& link) {
  Assimp::Importer importer;
  // ROS keeps a Collada file's Z_UP as written rather than turning it to assimp's Y_UP
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // points and lines are dropped: a visual is its triangles
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    return Bad(urdf_file, line, link,
               "cannot read the mesh " + path + ": " + importer.GetErrorString());
  }
  auto mesh = std::make_shared<model::TriangleMesh>();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& am = *scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(mesh->vertex_count());
    for (unsigned v = 0; v < am.mNumVertices; ++v) {
      const aiVector3D& p = am.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        return Bad(urdf_file, line, link,
                   "the mesh " + path + " has a vertex that is not a finite number");
      }
      mesh->positions.insert(mesh->positions.end(), {p.x, p.y, p.z});
    }
    for (unsigned f = 0; f < am.mNumFaces; ++f) {
      const aiFace& face = am.mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) mesh->indices.push_back(base + face.mIndices[k]);
    }
  }
  if (mesh->triangle_count() == 0) {
    return Bad(urdf_file, line, link, "the mesh " + path + " has no triangles");
  }
  return std::shared_ptr<const model::TriangleMesh>(std::move(mesh));
}

}  // namespace tocsim::io
