// render/assets/model.h: spacecraft models from files (glTF 2.0, OBJ and the other formats
// assimp reads) as one mesh a material, and the bundled models (data/models/, made by
// data/generate/make_models.cpp) chosen by the CDM's OBJECT_TYPE.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "render/scene/mesh.h"

namespace apsis::render {

// The triangles of one material of a model.
struct ModelPart {
  std::string material;          // its name in the file
  std::array<float, 3> color{};  // the material's diffuse colour, 0..1 RGB
  bool has_color = false;        // false: the file gives none (assimp's default material)
  MeshData mesh;                 // [the file's units]
};

struct ModelData {
  std::vector<ModelPart> parts;  // one a material, in the file's material order
  MeshData merged() const;       // all parts as one mesh
};

// Every mesh of the file's scene with its node transforms applied, triangulated, with smooth
// normals where the file has none, gathered by material [the file's units: the bundled models
// are in metres]. Throws apsis::InputError naming the file when assimp cannot read it or it
// holds no triangles.
ModelData load_model(const std::string& path);

// A model on the GPU: one mesh a part, with the parts' colours and the bounding box.
struct GpuModel {
  explicit GpuModel(const ModelData& data);
  std::vector<std::unique_ptr<Mesh>> meshes;
  std::vector<ModelPart> parts;  // their names and colours (the meshes' CPU data dropped)
  Eigen::Vector3f lower, upper;  // [the file's units]
};

// The bundled model for an OBJECT_TYPE: PAYLOAD a satellite bus with solar wings and an
// antenna, ROCKET BODY a spent stage, DEBRIS a fragment; UNKNOWN, empty or anything else a
// fragment too (the most common unknown object). Folder: $APSIS_MODEL_DIR, else the source
// tree's data/models.
std::string bundled_model_path(const std::string& object_type);

// Whether OBJECT_TYPE names a known kind ("PAYLOAD", "ROCKET BODY", "DEBRIS"), for the legend.
std::string model_kind(const std::string& object_type);

}  // namespace apsis::render
