// The MIT 6.837 scene format (both revisions; render/readers/mit6837.md): cameras,
// Background, Lights, Materials, Group with MaterialIndex scoping, Sphere, Plane, Triangle,
// TriangleMesh (OBJ) and Transform with every xform, read into a csgrt::Scene.
//
// Choices that make the course's scenes render as the course intended:
//  * A Group is a union; Sphere and TriangleMesh (when closed) are solids, so their first
//    boundary is the course's closest hit.
//  * Plane { normal n offset d } is the half-space n . p <= d: its boundary is the course's
//    plane and its outside is where the normal points (floors seen from above, walls from the
//    front, as in every course scene). A camera below a floor sits inside the solid and sees
//    the plane's back; objects below the floor are hidden by it from above, as in the course.
//  * Triangle is a surface (it bounds no volume). An OBJ mesh that is not closed is loaded as
//    its triangles, surfaces too.
//  * MaterialIndex k sets the material of every following object in file order, across Group
//    boundaries and nesting (the course's scoping "ignores any tree hierarchy").
//  * xforms compose M = M * X in the order listed (the first listed is applied last);
//    Matrix { 16 } (row-major, F04) and Matrix4f { 16 } (column-major, later revision) are
//    left-multiplied, M = X * M, as the course's parsers did.
//  * Procedural materials (Checkerboard, Noise, Marble, Wood) render as their first material;
//    reflective, transparent and refractive parameters are read and ignored.
//  * No Lights block: ambient white and no lights (the course's flat-colour scenes).
//  * Display: back faces are shaded black unless -shade_back (Scene::shadeBack), normals are
//    shown as |n|, the orthographic camera counts hits behind it, colours are written linear.
#pragma once

#include <string>

#include "render/readers/scene_load.h"
#include "render/scene.h"

namespace csgrt {

// True when the first token of the text is one of the format's top-level blocks.
bool LooksLikeMit6837(const std::string& text);

// Parses scene text; `path` names it in errors and is the base of obj_file paths.
Scene ReadMit6837Scene(const std::string& text, const std::string& path,
                       const SceneLimits& limits = {});

}  // namespace csgrt
