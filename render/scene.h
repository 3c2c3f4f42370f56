// A scene as every reader produces it (JSON, OpenSCAD, MIT 6.837) and the renderer consumes it.
#pragma once

#include <string>
#include <vector>

#include "csg/base/math.h"
#include "csg/base/source_loc.h"
#include "csg/node.h"

namespace csgrt {

// Something a reader accepted but that does not (yet) change the image: said once per file and
// field, at its first use, so a scene that uses it keeps rendering and its author knows.
struct Warning {
  SourceLoc where;
  std::string message;
  // "FILE:LINE:COL: warning: message"
  std::string ToString() const { return where.ToString() + ": warning: " + message; }
};

struct Material {
  std::string name;
  Vec3 diffuse = Vec3(0.8, 0.8, 0.8);
  // Phong terms as read (JSON materials, MIT 6.837 PhongMaterial). The shader does not use them
  // yet, and the readers warn where a scene sets them.
  Vec3 specular = Vec3::Zero();
  double shininess = 0;
};

struct Light {
  enum class Kind { kPoint, kDirectional };
  Kind kind = Kind::kPoint;
  Vec3 position = Vec3::Zero();     // point
  Vec3 direction = Vec3(0, 0, -1);  // directional: the direction the light travels
  Vec3 color = Vec3::Ones();        // point: intensity I (radiance I / falloff); directional: C
  // Point lights: I / (c + l r + q r^2). The native format's default is (0, 0, 1): 1/r^2.
  Vec3 attenuation = Vec3(0, 0, 1);
};

struct Camera {
  enum class Kind { kPerspective, kOrthographic };
  Kind kind = Kind::kPerspective;
  Vec3 eye = Vec3(0, 0, 5);
  Vec3 direction = Vec3(0, 0, -1);  // viewing direction (need not be unit)
  Vec3 up = Vec3(0, 1, 0);
  double fovDegrees = 40;  // perspective: vertical field of view
  double size = 5;         // orthographic: height of the view in world units
  // Orthographic cameras count hits behind the eye (the seed's convention): tmin = -inf.
  bool hitsBehindEye = false;
};

struct Scene {
  std::string path;  // the file it was read from
  Camera camera;
  bool cameraGiven = false;  // false: the reader left the camera to be framed automatically
  int width = 800, height = 600, samples = 1;
  Vec3 background = Vec3::Zero();
  Vec3 ambient = Vec3(0.1, 0.1, 0.1);
  std::vector<Light> lights;
  std::vector<Material> materials;  // Node::material indexes this
  NodePtr root;                     // null: an empty scene
  // Readers' own display conventions (MIT 6.837: shade back faces, |n| normals).
  bool shadeBack = true;
  // Normal view as (|nx|, |ny|, |nz|) (MIT 6.837) instead of (n + 1) / 2.
  bool absNormals = false;
  // Colours are display values, written without sRGB encoding (OpenSCAD's and the course's
  // images were).
  bool linearOutput = false;
  // The reader that made the scene ("json", "openscad", "mit6837"); commands use it to apply
  // that format's command-line conventions (e.g. OpenSCAD's --camera).
  std::string format;
  // What the reader accepted but the renderer will not show (Warning); LoadScene prints them.
  std::vector<Warning> warnings;
};

}  // namespace csgrt
