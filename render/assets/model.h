// render/assets/model.h: spacecraft models from files (glTF 2.0, OBJ and the other formats
// assimp reads) as one mesh, and the bundled models (data/models/, made by
// data/generate/make_models.cpp) chosen by the CDM's OBJECT_TYPE.
#pragma once
#include <string>

#include "render/scene/mesh.h"

namespace apsis::render {

// Every mesh of the file's scene with its node transforms applied, triangulated, with smooth
// normals where the file has none [the file's units: the bundled models are in metres]. Throws
// apsis::InputError naming the file when assimp cannot read it or it holds no triangles.
MeshData load_model(const std::string& path);

// The bundled model for an OBJECT_TYPE: PAYLOAD a satellite bus with solar wings and an
// antenna, ROCKET BODY a spent stage, DEBRIS a fragment; UNKNOWN, empty or anything else a
// fragment too (the most common unknown object). Folder: $APSIS_MODEL_DIR, else the source
// tree's data/models.
std::string bundled_model_path(const std::string& object_type);

// Whether OBJECT_TYPE names a known kind ("PAYLOAD", "ROCKET BODY", "DEBRIS"), for the legend.
std::string model_kind(const std::string& object_type);

}  // namespace apsis::render
