#include "render/assets/model.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "compute/core/input_error.h"

#ifndef APSIS_MODEL_DIR
#define APSIS_MODEL_DIR "data/models"
#endif

namespace apsis::render {

namespace {
void add_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
              std::vector<MeshData>& out) {
  const aiMatrix4x4 t = parent * node.mTransformation;
  Eigen::Affine3d transform = Eigen::Affine3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) transform.matrix()(r, c) = t[r][c];
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !mesh.HasNormals()) continue;
    MeshData part;
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D& p = mesh.mVertices[i];
      const aiVector3D& n = mesh.mNormals[i];
      part.positions.emplace_back(p.x, p.y, p.z);
      part.normals.emplace_back(n.x, n.y, n.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      part.indices.insert(part.indices.end(),
                          {face.mIndices[0], face.mIndices[1], face.mIndices[2]});
    }
    out.at(mesh.mMaterialIndex).append(part, transform);
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) add_node(scene, *node.mChildren[c], t, out);
}

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}
}  // namespace

ModelData load_model(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path, 0, "", "model file not found");
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                                  aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode) {
    throw InputError(path, 0, "",
                     std::string("not a model assimp can read: ") + importer.GetErrorString());
  }
  std::vector<MeshData> by_material(std::max(1u, scene->mNumMaterials));
  add_node(*scene, *scene->mRootNode, aiMatrix4x4(), by_material);
  ModelData out;
  for (unsigned k = 0; k < by_material.size(); ++k) {
    if (by_material[k].indices.empty()) continue;
    ModelPart part;
    part.mesh = std::move(by_material[k]);
    if (k < scene->mNumMaterials) {
      const aiMaterial& mat = *scene->mMaterials[k];
      aiString name;
      if (mat.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) part.material = name.C_Str();
      aiColor3D diffuse;
      // The importer's own material for a file without any (OBJ: "DefaultMaterial"; glTF 2.0:
      // an unnamed one, the format's white default) is no colour of the model's.
      if (!part.material.empty() && part.material != AI_DEFAULT_MATERIAL_NAME &&
          mat.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
        part.color = {diffuse.r, diffuse.g, diffuse.b};
        part.has_color = true;
      }
    }
    out.parts.push_back(std::move(part));
  }
  if (out.parts.empty()) throw InputError(path, 0, "", "the model has no triangles");
  return out;
}

MeshData ModelData::merged() const {
  MeshData m;
  for (const ModelPart& p : parts) m.append(p.mesh);
  return m;
}

GpuModel::GpuModel(const ModelData& data) {
  lower = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  upper = -lower;
  for (const ModelPart& p : data.parts) {
    meshes.push_back(std::make_unique<Mesh>(p.mesh));
    lower = lower.cwiseMin(meshes.back()->lower());
    upper = upper.cwiseMax(meshes.back()->upper());
    ModelPart described = p;
    described.mesh = {};
    parts.push_back(std::move(described));
  }
}

std::string model_kind(const std::string& object_type) {
  const std::string t = upper(object_type);
  if (t == "PAYLOAD") return "payload";
  if (t == "ROCKET BODY") return "rocket body";
  if (t == "DEBRIS") return "debris";
  return "unknown";
}

std::string bundled_model_path(const std::string& object_type) {
  namespace fs = std::filesystem;
  fs::path dir = APSIS_MODEL_DIR;
  if (const char* env = std::getenv("APSIS_MODEL_DIR"); env && *env) dir = env;
  const std::string kind = model_kind(object_type);
  const char* file = kind == "payload"       ? "satellite.obj"
                     : kind == "rocket body" ? "rocket_body.obj"
                                             : "debris.obj";
  return (dir / file).string();
}

}  // namespace apsis::render
