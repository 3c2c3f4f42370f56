#include "render/readers/mit6837.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "csg/base/input_error.h"
#include "primitives/halfspace.h"
#include "primitives/mesh.h"
#include "primitives/sphere.h"
#include "primitives/triangle.h"
#include "render/readers/mesh_io.h"

namespace csgrt {

namespace {

struct Token {
  std::string text;
  int line = 0, col = 0;
};

// Whitespace-separated tokens, as the course's fscanf("%s") read them; '{' and '}' are also
// split off a word they touch (the course needed spaces around them; accepting both is a
// superset).
std::vector<Token> Tokenize(const std::string& t) {
  std::vector<Token> out;
  int line = 1, col = 1;
  size_t i = 0;
  auto advance = [&](size_t n) {
    for (size_t k = 0; k < n; ++k, ++i) {
      if (t[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
  };
  while (i < t.size()) {
    const char c = t[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      advance(1);
      continue;
    }
    Token tok;
    tok.line = line;
    tok.col = col;
    if (c == '{' || c == '}') {
      tok.text = std::string(1, c);
      advance(1);
    } else {
      size_t j = i;
      while (j < t.size() && !std::isspace(static_cast<unsigned char>(t[j])) && t[j] != '{' &&
             t[j] != '}')
        ++j;
      tok.text = t.substr(i, j - i);
      advance(j - i);
    }
    out.push_back(std::move(tok));
  }
  return out;
}

bool IsTopLevelKeyword(const std::string& s) {
  return s == "OrthographicCamera" || s == "PerspectiveCamera" || s == "Background" ||
         s == "Lights" || s == "Materials" || s == "Group";
}

Mat4 Embed(const Mat3& r) {
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() = r;
  return m;
}

Mat3 AxisRotation(int axis, double degrees) {
  const double a = degrees * kPi / 180.0, c = std::cos(a), s = std::sin(a);
  Mat3 m = Mat3::Identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  m(i, i) = c;
  m(i, j) = -s;
  m(j, i) = s;
  m(j, j) = c;
  return m;
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& path, const SceneLimits& limits, Scene& scene)
      : toks_(Tokenize(text)), path_(path), limits_(limits), scene_(scene) {
    if (!toks_.empty()) end_ = {"", toks_.back().line, toks_.back().col};
  }

  void File() {
    bool sawLights = false, sawGroup = false;
    while (!AtEnd()) {
      const Token& t = Peek();
      if (t.text == "OrthographicCamera" || t.text == "PerspectiveCamera") {
        ParseCamera();
      } else if (t.text == "Background") {
        ParseBackground();
      } else if (t.text == "Lights") {
        ParseLights();
        sawLights = true;
      } else if (t.text == "Materials") {
        ParseMaterials();
      } else if (t.text == "Group") {
        if (sawGroup) Fail(t, "a second top-level Group (the scene has one)");
        sawGroup = true;
        scene_.root = ParseGroup(1);
      } else {
        Fail(t,
             "expected OrthographicCamera, PerspectiveCamera, Background, Lights, Materials "
             "or Group, found '" +
                 t.text + "'");
      }
    }
    // The course's parser: no Lights means flat colour (ambient white).
    if (!sawLights) scene_.ambient = Vec3::Ones();
  }

 private:
  bool AtEnd() const { return pos_ >= toks_.size(); }
  // At the end: an empty token placed at the last one.
  const Token& Peek() const { return AtEnd() ? end_ : toks_[pos_]; }
  Token Next() {
    if (AtEnd()) {
      throw InputError(path_, end_.line, end_.col, "unexpected end of file");
    }
    return toks_[pos_++];
  }
  [[noreturn]] void Fail(const Token& t, const std::string& what) const {
    throw InputError(path_, t.line, t.col, what);
  }
  void Expect(const char* s, const char* context) {
    if (AtEnd()) Next();
    const Token t = Next();
    if (t.text != s)
      Fail(t, std::string("expected '") + s + "' " + context + ", found '" + t.text + "'");
  }
  bool Accept(const char* s) {
    if (!AtEnd() && Peek().text == s) {
      ++pos_;
      return true;
    }
    return false;
  }
  double Number(const char* what) {
    const Token t = Next();
    char* end = nullptr;
    const double x = std::strtod(t.text.c_str(), &end);
    if (t.text.empty() || end != t.text.c_str() + t.text.size() || !std::isfinite(x))
      Fail(t, std::string("expected a number for ") + what + ", found '" + t.text + "'");
    return x;
  }
  int Integer(const char* what) {
    const Token t = Next();
    char* end = nullptr;
    const long x = std::strtol(t.text.c_str(), &end, 10);
    if (t.text.empty() || end != t.text.c_str() + t.text.size() || x < 0 || x > (1L << 30))
      Fail(t, std::string("expected a whole number for ") + what + ", found '" + t.text + "'");
    return static_cast<int>(x);
  }
  Vec3 Vector(const char* what) {
    const double x = Number(what), y = Number(what), z = Number(what);
    return Vec3(x, y, z);
  }
  void CheckDepth(size_t depth, const Token& t) const {
    if (depth > limits_.maxDepth)
      Fail(t, "nesting deeper than the limit of " + std::to_string(limits_.maxDepth) +
                  " (SceneLimits::maxDepth)");
  }
  void Count(const Token& t) {
    if (++nodes_ > limits_.maxNodes)
      Fail(t, "more than " + std::to_string(limits_.maxNodes) + " objects (SceneLimits::maxNodes)");
  }

  // ---- Cameras, background, lights ----

  void ParseCamera() {
    const Token head = Next();
    const bool ortho = head.text == "OrthographicCamera";
    Expect("{", ("after " + head.text).c_str());
    Camera& c = scene_.camera;
    bool center = false, direction = false, up = false, size = false;
    while (!Accept("}")) {
      const Token k = Next();
      if (k.text == "center") {
        c.eye = Vector("center");
        center = true;
      } else if (k.text == "direction") {
        c.direction = Vector("direction");
        direction = true;
      } else if (k.text == "up") {
        c.up = Vector("up");
        up = true;
      } else if (ortho && k.text == "size") {
        c.size = Number("size");
        size = true;
      } else if (!ortho && k.text == "angle") {
        c.fovDegrees = Number("angle");  // the full (vertical) field of view, in degrees
        size = true;
      } else {
        Fail(k, "expected center, direction, up or " + std::string(ortho ? "size" : "angle") +
                    " in " + head.text + ", found '" + k.text + "'");
      }
    }
    if (!center || !direction || !up || !size)
      Fail(head, head.text + " needs center, direction, up and " + (ortho ? "size" : "angle"));
    c.kind = ortho ? Camera::Kind::kOrthographic : Camera::Kind::kPerspective;
    c.hitsBehindEye = ortho;  // the course's orthographic tmin is -infinity
    scene_.cameraGiven = true;
  }

  void ParseBackground() {
    const Token head = Next();
    Expect("{", "after Background");
    while (!Accept("}")) {
      const Token k = Next();
      if (k.text == "color") {
        scene_.background = Vector("color");
      } else if (k.text == "ambientLight") {
        scene_.ambient = Vector("ambientLight");
      } else if (k.text == "cubeMap") {
        Next();  // a folder of environment images: the plain colour is used
      } else {
        Fail(k, "expected color, ambientLight or cubeMap in Background, found '" + k.text + "'");
      }
    }
  }

  void ParseLights() {
    Next();
    Expect("{", "after Lights");
    Expect("numLights", "at the start of Lights");
    const int n = Integer("numLights");
    for (int i = 0; i < n; ++i) {
      const Token t = Next();
      Light l;
      if (t.text == "DirectionalLight") {
        l.kind = Light::Kind::kDirectional;
        Expect("{", "after DirectionalLight");
        while (!Accept("}")) {
          const Token k = Next();
          if (k.text == "direction")
            l.direction = Vector("direction");
          else if (k.text == "color")
            l.color = Vector("color");
          else
            Fail(k, "expected direction or color in DirectionalLight, found '" + k.text + "'");
        }
        if (!(l.direction.squaredNorm() > 0)) Fail(t, "DirectionalLight direction is zero");
        l.direction.normalize();
      } else if (t.text == "PointLight") {
        l.kind = Light::Kind::kPoint;
        l.attenuation = Vec3(1, 0, 0);  // the course's default: no falloff
        Expect("{", "after PointLight");
        while (!Accept("}")) {
          const Token k = Next();
          if (k.text == "position") {
            l.position = Vector("position");
          } else if (k.text == "color") {
            l.color = Vector("color");
          } else if (k.text == "attenuation") {
            l.attenuation = Vector("attenuation");
          } else if (k.text == "falloff") {
            l.attenuation = Vec3(0, 0, Number("falloff"));  // later revision: I / (a d^2)
          } else {
            Fail(k, "expected position, color, attenuation or falloff in PointLight, found '" +
                        k.text + "'");
          }
        }
      } else {
        Fail(t, "expected DirectionalLight or PointLight (light " + std::to_string(i + 1) + " of " +
                    std::to_string(n) + "), found '" + t.text + "'");
      }
      scene_.lights.push_back(l);
    }
    Expect("}", "after the lights (numLights says how many)");
  }

  // ---- Materials ----

  void ParseMaterials() {
    Next();
    Expect("{", "after Materials");
    Expect("numMaterials", "at the start of Materials");
    const int n = Integer("numMaterials");
    for (int i = 0; i < n; ++i) {
      const Token t = Next();
      Material m;
      m.name = "material" + std::to_string(i);
      m.diffuse = Vec3::Ones();
      m.shininess = 1;
      if (t.text == "Material" || t.text == "PhongMaterial") {
        Expect("{", ("after " + t.text).c_str());
        while (!Accept("}")) {
          const Token k = Next();
          if (k.text == "diffuseColor") {
            m.diffuse = Vector("diffuseColor");
          } else if (k.text == "specularColor") {
            m.specular = Vector("specularColor");
          } else if (k.text == "exponent" || k.text == "shininess") {
            m.shininess = Number(k.text.c_str());
          } else if (k.text == "reflectiveColor" || k.text == "transparentColor") {
            Vector(k.text.c_str());
          } else if (k.text == "indexOfRefraction") {
            Number("indexOfRefraction");
          } else if (k.text == "bump" || k.text == "texture") {
            Next();  // an image file name
          } else {
            Fail(k,
                 "expected diffuseColor, specularColor, exponent, shininess, "
                 "reflectiveColor, transparentColor or indexOfRefraction in " +
                     t.text + ", found '" + k.text + "'");
          }
        }
      } else if (t.text == "Checkerboard" || t.text == "Noise" || t.text == "Marble" ||
                 t.text == "Wood") {
        Expect("{", ("after " + t.text).c_str());
        int first = -1;
        while (!Accept("}")) {
          const Token k = Next();
          if (k.text == "Transform") {
            ParseXforms(0);
            Expect("}", "after the material's Transform");
          } else if (k.text == "materialIndex") {
            const Token at = Peek();
            const int idx = Integer("materialIndex");
            if (idx >= i)
              Fail(at, "materialIndex must name an earlier material (0.." + std::to_string(i - 1) +
                           ")");
            if (first < 0) first = idx;
          } else if (k.text == "octaves") {
            Integer("octaves");
          } else if (k.text == "frequency" || k.text == "amplitude") {
            Number(k.text.c_str());
          } else {
            Fail(k, "unexpected '" + k.text + "' in " + t.text);
          }
        }
        if (first < 0) Fail(t, t.text + " needs materialIndex");
        // Procedural: rendered as its first material.
        const Material& base = scene_.materials[first];
        m.diffuse = base.diffuse;
        m.specular = base.specular;
        m.shininess = base.shininess;
      } else {
        Fail(t,
             "expected Material, PhongMaterial, Checkerboard, Noise, Marble or Wood "
             "(material " +
                 std::to_string(i + 1) + " of " + std::to_string(n) + "), found '" + t.text + "'");
      }
      scene_.materials.push_back(m);
    }
    Expect("}", "after the materials (numMaterials says how many)");
  }

  // ---- Objects ----

  SourceLoc Origin(const Token& t) const { return SourceLoc{path_, t.line, t.col}; }

  NodePtr Leaf(std::shared_ptr<const Primitive> p, const Token& at) {
    NodePtr n = MakePrimitive(std::move(p), currentMaterial_);
    n->origin = Origin(at);
    return n;
  }

  NodePtr ParseGroup(size_t depth) {
    const Token head = Next();  // "Group"
    CheckDepth(depth, head);
    Count(head);
    Expect("{", "after Group");
    Expect("numObjects", "at the start of Group");
    const int n = Integer("numObjects");
    std::vector<NodePtr> kids;
    int count = 0;
    while (!Accept("}")) {
      if (Peek().text == "MaterialIndex") {
        Next();
        const Token at = Peek();
        const int idx = Integer("MaterialIndex");
        if (idx >= static_cast<int>(scene_.materials.size()))
          Fail(at, "MaterialIndex " + std::to_string(idx) + " is out of range (" +
                       std::to_string(scene_.materials.size()) + " materials)");
        currentMaterial_ = idx;
        continue;
      }
      if (AtEnd()) Fail(head, "this Group is never closed by '}'");
      ++count;
      if (count > n)
        Fail(Peek(), "Group says numObjects " + std::to_string(n) + " but has more objects");
      if (NodePtr obj = ParseObject(depth + 1)) kids.push_back(std::move(obj));
    }
    if (count != n)
      Fail(head,
           "Group says numObjects " + std::to_string(n) + " but has " + std::to_string(count));
    if (kids.empty()) return nullptr;
    if (kids.size() == 1) return std::move(kids.front());
    NodePtr u = MakeUnion(std::move(kids));
    u->origin = Origin(head);
    return u;
  }

  // The recursion runs ParseGroup / ParseTransform -> ParseObject -> ...; the leaves and the
  // xforms are parsed out of line so their big frames (about 6 and 11 KB under ASan) stay off
  // the recursion's stack, and maxDepth levels fit in the default 8 MB stack in every build.
  NodePtr ParseObject(size_t depth) {
    const Token t = Peek();
    CheckDepth(depth, t);
    if (t.text == "Group") return ParseGroup(depth);
    Next();
    Count(t);
    if (t.text != "Transform") return ParseLeafObject(t);
    try {
      return ParseTransform(t, depth);
    } catch (const std::invalid_argument& e) {
      Fail(t, t.text + ": " + e.what());
    }
  }

  [[gnu::noinline]] NodePtr ParseLeafObject(const Token& t) {
    try {
      if (t.text == "Sphere") {
        Expect("{", "after Sphere");
        Expect("center", "in Sphere");
        const Vec3 c = Vector("center");
        Expect("radius", "in Sphere");
        const double r = Number("radius");
        Expect("}", "after the Sphere's radius");
        return Leaf(std::make_shared<Sphere>(c, r), t);
      }
      if (t.text == "Plane") {
        Expect("{", "after Plane");
        Expect("normal", "in Plane");
        const Vec3 n = Vector("normal");
        Expect("offset", "in Plane");
        const double d = Number("offset");
        Expect("}", "after the Plane's offset");
        return Leaf(std::make_shared<HalfSpace>(n, d), t);
      }
      if (t.text == "Triangle") {
        Expect("{", "after Triangle");
        Vec3 v[3];
        for (int i = 0; i < 3; ++i) {
          const std::string key = "vertex" + std::to_string(i);
          Expect(key.c_str(), "in Triangle");
          v[i] = Vector(key.c_str());
        }
        Expect("}", "after the Triangle's vertices");
        return Leaf(std::make_shared<Triangle>(v[0], v[1], v[2]), t);
      }
      if (t.text == "TriangleMesh") return ParseTriangleMesh(t);
    } catch (const std::invalid_argument& e) {
      Fail(t, t.text + ": " + e.what());
    }
    Fail(t,
         "expected an object (Group, Sphere, Plane, Triangle, TriangleMesh or Transform), "
         "found '" +
             t.text + "'");
  }

  NodePtr ParseTriangleMesh(const Token& t) {
    Expect("{", "after TriangleMesh");
    Expect("obj_file", "in TriangleMesh");
    const Token file = Next();
    Expect("}", "after the obj_file name");
    // Relative to the scene file's folder (the course ran from there).
    std::filesystem::path p(file.text);
    if (p.is_relative()) p = std::filesystem::path(path_).parent_path() / p;
    PolyMesh mesh;
    try {
      MeshLimits meshLimits;
      meshLimits.maxVertices = limits_.maxMeshVertices;
      meshLimits.maxTriangles = limits_.maxMeshTriangles;
      meshLimits.maxFileBytes = limits_.maxFileBytes;
      mesh = LoadMesh(p.string(), meshLimits);
    } catch (const InputError& e) {
      Fail(file, std::string("cannot read the mesh: ") + e.what());
    }
    try {
      return Leaf(std::make_shared<Mesh>(mesh), t);
    } catch (const std::invalid_argument&) {
      // Not closed (or not a solid): its triangles, as surfaces, are what the course drew.
    }
    std::vector<NodePtr> tris;
    for (const auto& tri : mesh.triangles) {
      const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      if (!((b - a).cross(c - a).squaredNorm() > 0)) continue;  // zero area: invisible
      tris.push_back(Leaf(std::make_shared<Triangle>(a, b, c), t));
    }
    if (tris.empty()) return nullptr;
    NodePtr u = MakeUnion(std::move(tris));
    u->origin = Origin(t);
    return u;
  }

  // The xforms of a Transform block up to its object (or, inside a procedural material, up to
  // its closing brace). Consumes the opening '{'.
  [[gnu::noinline]] Mat4 ParseXforms(size_t depth) {
    Expect("{", "after Transform");
    Mat4 m = Mat4::Identity();
    for (;;) {
      const std::string& k = Peek().text;
      if (k == "Scale") {
        Next();
        const Vec3 s = Vector("Scale");
        m = m * Embed(s.asDiagonal());
      } else if (k == "UniformScale") {
        Next();
        m = m * Embed(Mat3::Identity() * Number("UniformScale"));
      } else if (k == "Translate") {
        Next();
        Mat4 t = Mat4::Identity();
        t.topRightCorner<3, 1>() = Vector("Translate");
        m = m * t;
      } else if (k == "XRotate" || k == "YRotate" || k == "ZRotate") {
        const int axis = k[0] - 'X';
        Next();
        m = m * Embed(AxisRotation(axis, Number(k.c_str())));
      } else if (k == "Rotate") {
        Next();
        Expect("{", "after Rotate");
        const Vec3 a = Vector("the Rotate axis");
        const double deg = Number("the Rotate angle");
        Expect("}", "after the Rotate angle");
        // The course's axis rotation, with the axis as written (it did not normalise it).
        const double r = deg * kPi / 180.0, c = std::cos(r), s = std::sin(r);
        Mat3 k3;
        k3 << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
        m = m * Embed(c * Mat3::Identity() + s * k3 + (1 - c) * a * a.transpose());
      } else if (k == "Matrix" || k == "Matrix4f") {
        const bool columnMajor = k == "Matrix4f";
        Next();
        Expect("{", "after Matrix");
        Mat4 x;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            const double v = Number("a matrix entry");
            if (columnMajor)
              x(b, a) = v;
            else
              x(a, b) = v;
          }
        Expect("}", "after the 16 matrix entries");
        m = x * m;
      } else {
        break;
      }
    }
    (void)depth;
    return m;
  }

  [[gnu::noinline]] NodePtr ParseTransform(const Token& t, size_t depth) {
    const Mat4 m = ParseXforms(depth);
    if (Peek().text == "}") {
      // A procedural material's Transform has no object; objects' Transforms need one.
      Fail(Peek(), "a Transform needs one object after its xforms");
    }
    NodePtr child = ParseObject(depth + 1);
    Expect("}", "after the Transform's object (a Transform holds exactly one)");
    if (!child) return nullptr;
    if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
      Fail(t, "Transform: projective matrices are not supported");
    return Transformed(std::move(child), Transform(m));
  }

  std::vector<Token> toks_;
  Token end_;
  size_t pos_ = 0;
  const std::string& path_;
  const SceneLimits& limits_;
  Scene& scene_;
  int currentMaterial_ = kNoMaterial;
  size_t nodes_ = 0;
};

}  // namespace

bool LooksLikeMit6837(const std::string& text) {
  size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  size_t j = i;
  while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) && text[j] != '{')
    ++j;
  return IsTopLevelKeyword(text.substr(i, j - i));
}

Scene ReadMit6837Scene(const std::string& text, const std::string& path,
                       const SceneLimits& limits) {
  Scene scene;
  scene.path = path;
  scene.format = "mit6837";
  // The course's defaults and display conventions.
  scene.background = Vec3::Constant(0.5);
  scene.ambient = Vec3::Zero();
  scene.width = scene.height = 512;  // the course's cameras assume square images
  scene.shadeBack = false;           // -shade_back turns it on
  scene.absNormals = true;
  scene.linearOutput = true;
  Parser parser(text, path, limits, scene);
  parser.File();
  return scene;
}

}  // namespace csgrt
