// data/generate/make_models.cpp: writes the bundled spacecraft models of data/models/ as
// Wavefront OBJ (metres; x forward along the velocity, z up, away from the Earth): a satellite
// bus with two solar wings on booms and a nadir antenna dish (PAYLOAD), a spent upper stage with
// its nozzle (ROCKET BODY) and a bent fragment of panel (DEBRIS, also UNKNOWN). They are made
// by the project from the render layer's primitive shapes (render/scene/mesh.h), never
// hand-edited: tests/render checks that this program reproduces them byte for byte. Each model
// has its parts in their own materials (NAME.mtl beside NAME.obj: a gold-foil bus, dark blue
// solar wings, a white dish), which render/assets/model keeps one mesh a material.
//
//   apsis_make_models data/models
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "render/scene/mesh.h"

using apsis::render::MeshData;
using Eigen::Affine3d;
using Eigen::AngleAxisd;
using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A part of a model in one material: its name in the .mtl and its diffuse colour (0..1 RGB).
struct Part {
  const char* material;
  double r, g, b;
  MeshData mesh;
};

Affine3d box_at(const Vector3d& centre, const Vector3d& half_size) {
  Affine3d t = Affine3d::Identity();
  t.translate(centre);
  t.scale(half_size);
  return t;
}

std::vector<Part> satellite() {
  Part bus{"gold_foil", 0.80, 0.60, 0.22, {}}, metal{"boom_metal", 0.62, 0.63, 0.66, {}};
  Part cells{"solar_cells", 0.10, 0.16, 0.42, {}}, dish_white{"dish_white", 0.92, 0.92, 0.90, {}};
  bus.mesh.append(apsis::render::make_box(),
                  box_at({0, 0, 0}, {0.8, 0.6, 0.6}));  // 1.6 x 1.2 x 1.2
  for (const double side : {-1.0, 1.0}) {
    // A boom along the orbit normal (y), then a 3.6 m x 1.4 m wing.
    Affine3d boom = Affine3d::Identity();
    boom.translate(Vector3d(0, side * 0.6, 0));
    boom.rotate(AngleAxisd(-side * kPi / 2, Vector3d::UnitX()));
    boom.scale(Vector3d(0.04, 0.04, 0.5));
    metal.mesh.append(apsis::render::make_cylinder(12), boom);
    cells.mesh.append(apsis::render::make_box(),
                      box_at({0, side * (1.1 + 1.8), 0}, {0.7, 1.8, 0.02}));
  }
  // The antenna: a mast down from the nadir face, then a dish opening towards the Earth.
  Affine3d mast = Affine3d::Identity();
  mast.translate(Vector3d(0.3, 0, -0.6));
  mast.scale(Vector3d(0.05, 0.05, -0.35));
  metal.mesh.append(apsis::render::make_cylinder(12), mast);
  Affine3d dish = Affine3d::Identity();
  dish.translate(Vector3d(0.3, 0, -1.15));
  dish.scale(Vector3d(0.55, 0.55, 0.2));
  dish_white.mesh.append(apsis::render::make_cone(32), dish);
  return {bus, metal, cells, dish_white};
}

std::vector<Part> rocket_body() {
  Part white{"stage_white", 0.86, 0.86, 0.84, {}}, nozzle_dark{"nozzle_dark", 0.22, 0.22, 0.24, {}};
  MeshData& m = white.mesh;
  // A 2.4 m wide, 6 m long stage along x, its nozzle at the back.
  Affine3d tank = Affine3d::Identity();
  tank.translate(Vector3d(-3, 0, 0));
  tank.rotate(AngleAxisd(kPi / 2, Vector3d::UnitY()));
  tank.scale(Vector3d(1.2, 1.2, 6));
  m.append(apsis::render::make_cylinder(40), tank);
  Affine3d dome = Affine3d::Identity();
  dome.translate(Vector3d(3, 0, 0));
  dome.scale(Vector3d(0.5, 1.2, 1.2));
  m.append(apsis::render::make_sphere(32, 16), dome);
  Affine3d nozzle = Affine3d::Identity();
  nozzle.translate(Vector3d(-4.2, 0, 0));
  nozzle.rotate(AngleAxisd(kPi / 2, Vector3d::UnitY()));
  nozzle.scale(Vector3d(0.8, 0.8, 1.2));
  nozzle_dark.mesh.append(apsis::render::make_cone(32), nozzle);
  return {white, nozzle_dark};
}

std::vector<Part> debris() {
  Part panel{"panel_grey", 0.66, 0.66, 0.68, {}};
  MeshData& m = panel.mesh;
  // Two pieces of a 0.8 m panel, bent 35 degrees along their shared edge, and a torn strut.
  m.append(apsis::render::make_box(), box_at({-0.25, 0, 0}, {0.25, 0.3, 0.02}));
  Affine3d bent = Affine3d::Identity();
  bent.rotate(AngleAxisd(35 * kPi / 180, Vector3d::UnitY()));
  bent.translate(Vector3d(0.2, 0.03, 0));
  bent.scale(Vector3d(0.2, 0.22, 0.02));
  m.append(apsis::render::make_box(), bent);
  Affine3d strut = Affine3d::Identity();
  strut.translate(Vector3d(-0.4, -0.2, 0.02));
  strut.rotate(AngleAxisd(0.5, Vector3d(0.3, 0.2, 1).normalized()));
  strut.scale(Vector3d(0.03, 0.03, 0.45));
  m.append(apsis::render::make_cylinder(8), strut);
  return {panel};
}

// Whole micrometres and 1e-6 normals: enough for a picture, and the same text on every machine.
// NAME.obj with one group a part (usemtl its material) and NAME.mtl with the materials.
void write_obj(const std::string& dir, const std::string& name, const std::vector<Part>& parts,
               const char* what) {
  const auto open = [](const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) {
      std::perror(path.c_str());
      std::exit(1);
    }
    return f;
  };
  std::FILE* f = open(dir + "/" + name + ".obj");
  std::fprintf(f,
               "# %s\n# Made by apsis's data/generate/make_models.cpp (metres; x forward, z up).\n"
               "mtllib %s.mtl\n",
               what, name.c_str());
  for (const Part& part : parts) {
    for (const auto& p : part.mesh.positions) {
      std::fprintf(f, "v %.6f %.6f %.6f\n", p.x(), p.y(), p.z());
    }
  }
  for (const Part& part : parts) {
    for (const auto& n : part.mesh.normals) {
      std::fprintf(f, "vn %.6f %.6f %.6f\n", n.x(), n.y(), n.z());
    }
  }
  unsigned base = 1;  // OBJ indices count from 1 over the whole file
  for (const Part& part : parts) {
    std::fprintf(f, "g %s\nusemtl %s\n", part.material, part.material);
    const MeshData& m = part.mesh;
    for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
      const unsigned a = m.indices[i] + base, b = m.indices[i + 1] + base,
                     c = m.indices[i + 2] + base;
      std::fprintf(f, "f %u//%u %u//%u %u//%u\n", a, a, b, b, c, c);
    }
    base += static_cast<unsigned>(m.positions.size());
  }
  std::fclose(f);
  std::FILE* mtl = open(dir + "/" + name + ".mtl");
  std::fprintf(mtl, "# Materials of %s.obj, made by apsis's data/generate/make_models.cpp.\n",
               name.c_str());
  for (const Part& part : parts) {
    std::fprintf(mtl, "newmtl %s\nKa 0 0 0\nKd %.3f %.3f %.3f\nKs 0.25 0.25 0.25\nNs 32\n",
                 part.material, part.r, part.g, part.b);
  }
  std::fclose(mtl);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_FOLDER\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  write_obj(dir, "satellite", satellite(),
            "PAYLOAD: a satellite bus with two solar wings and a nadir antenna dish");
  write_obj(dir, "rocket_body", rocket_body(), "ROCKET BODY: a spent upper stage");
  write_obj(dir, "debris", debris(), "DEBRIS: a bent panel fragment with a strut");
  return 0;
}
