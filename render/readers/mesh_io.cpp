#include "render/readers/mesh_io.h"

#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace csgrt {

namespace {

struct Token {
  std::string_view text;
  int column;  // 1-based
};

// Splits text into lines (\n or \r\n) and lines into whitespace-separated tokens, dropping
// everything after `comment` (0: none).
class LineReader {
 public:
  LineReader(std::string_view data, char comment) : data_(data), comment_(comment) {}

  // False at end of input. Line numbers are 1-based.
  bool Next(std::vector<Token>& tokens) {
    tokens.clear();
    if (pos_ >= data_.size()) return false;
    size_t end = data_.find('\n', pos_);
    if (end == std::string_view::npos) end = data_.size();
    std::string_view line = data_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_;
    if (comment_) {
      const size_t c = line.find(comment_);
      if (c != std::string_view::npos) line = line.substr(0, c);
    }
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && IsSpace(line[i])) ++i;
      if (i >= line.size()) break;
      const size_t start = i;
      while (i < line.size() && !IsSpace(line[i])) ++i;
      tokens.push_back(Token{line.substr(start, i - start), int(start) + 1});
    }
    return true;
  }
  int line() const { return line_; }

 private:
  static bool IsSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
  }
  std::string_view data_;
  char comment_;
  size_t pos_ = 0;
  int line_ = 0;
};

std::string Quote(std::string_view s) {
  if (s.size() > 40) return "'" + std::string(s.substr(0, 40)) + "...'";
  return "'" + std::string(s) + "'";
}

class Parser {
 public:
  Parser(std::string name, const MeshLimits& limits) : name_(std::move(name)), limits_(limits) {}

  [[noreturn]] void Fail(int line, int column, const std::string& message) const {
    throw InputError(name_, line, column, message);
  }

  double Number(const Token& t, int line, const char* what) const {
    std::string_view s = t.text;
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    double v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      Fail(line, t.column, std::string("expected ") + what + " (a number), found " + Quote(t.text));
    if (!std::isfinite(v))
      Fail(line, t.column,
           std::string("expected ") + what + " to be finite, found " + Quote(t.text));
    return v;
  }

  // A non-negative integer (counts, OFF indices).
  uint64_t Count(const Token& t, int line, const char* what) const {
    uint64_t v = 0;
    const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size())
      Fail(line, t.column,
           std::string("expected ") + what + " (a non-negative integer), found " + Quote(t.text));
    return v;
  }

  void AddVertex(PolyMesh& m, const Vec3& v, int line, int column) const {
    if (m.vertices.size() >= limits_.maxVertices)
      Fail(line, column,
           "too many vertices (the limit is " + std::to_string(limits_.maxVertices) + ")");
    m.vertices.push_back(v);
  }
  // Fan triangulation of a polygon given by vertex indices.
  void AddPolygon(PolyMesh& m, const std::vector<uint32_t>& poly, int line, int column) const {
    if (m.triangles.size() + (poly.size() - 2) > limits_.maxTriangles)
      Fail(line, column,
           "too many triangles (the limit is " + std::to_string(limits_.maxTriangles) + ")");
    for (size_t k = 1; k + 1 < poly.size(); ++k)
      m.triangles.push_back({poly[0], poly[k], poly[k + 1]});
  }

  const std::string& name() const { return name_; }
  const MeshLimits& limits() const { return limits_; }

 private:
  std::string name_;
  MeshLimits limits_;
};

// ---- OBJ
// -----------------------------------------------------------------------------------------

PolyMesh ParseObj(std::string_view data, const Parser& p) {
  PolyMesh m;
  LineReader in(data, '#');
  std::vector<Token> tok;
  std::vector<uint32_t> poly;
  while (in.Next(tok)) {
    if (tok.empty()) continue;
    const int line = in.line();
    const std::string_view kw = tok[0].text;
    if (kw == "v") {
      // x y z, then an optional w or vertex colour, which are ignored.
      if (tok.size() < 4)
        p.Fail(line, tok.back().column + int(tok.back().text.size()),
               "expected three coordinates after 'v'");
      Vec3 v;
      for (int k = 0; k < 3; ++k) v[k] = p.Number(tok[1 + k], line, "a vertex coordinate");
      p.AddVertex(m, v, line, tok[0].column);
    } else if (kw == "f") {
      if (tok.size() < 4)
        p.Fail(line, tok.back().column + int(tok.back().text.size()),
               "expected at least three vertices after 'f'");
      poly.clear();
      for (size_t k = 1; k < tok.size(); ++k) {
        const Token& t = tok[k];
        // v, v/vt, v//vn or v/vt/vn: only the first number matters.
        std::string_view s = t.text.substr(0, t.text.find('/'));
        long long idx = 0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), idx);
        if (r.ec != std::errc() || r.ptr != s.data() + s.size() || idx == 0)
          p.Fail(line, t.column,
                 "expected a vertex index (a non-zero integer, optionally followed by /vt/vn), "
                 "found " +
                     Quote(t.text));
        const long long n = (long long)m.vertices.size();
        const long long resolved = idx > 0 ? idx - 1 : n + idx;  // negative: relative to the end
        if (resolved < 0 || resolved >= n)
          p.Fail(line, t.column,
                 "vertex index " + std::to_string(idx) + " is out of range (" + std::to_string(n) +
                     " vertices defined so far)");
        poly.push_back(uint32_t(resolved));
      }
      p.AddPolygon(m, poly, line, tok[0].column);
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, p, ...: not geometry of a solid; ignored.
  }
  return m;
}

// ---- OFF
// -----------------------------------------------------------------------------------------

PolyMesh ParseOff(std::string_view data, const Parser& p) {
  PolyMesh m;
  LineReader in(data, '#');
  std::vector<Token> tok;
  auto nextNonEmpty = [&](const char* expected) {
    while (in.Next(tok))
      if (!tok.empty()) return;
    p.Fail(in.line() + 1, 1, std::string("unexpected end of file: expected ") + expected);
  };
  nextNonEmpty("the OFF header");
  // [ST][C][N][4][n]OFF: the letters only add per-vertex data after x y z, which is ignored.
  const std::string_view h = tok[0].text;
  if (h.size() >= 3 && h.substr(h.size() - 3) == "OFF") {
    if (h.find_first_not_of("STCN") != h.size() - 3)
      p.Fail(in.line(), tok[0].column, "unsupported OFF variant " + Quote(h));
    if (tok.size() == 1)
      nextNonEmpty("the vertex, face and edge counts");
    else
      tok.erase(tok.begin());
  }
  const int countLine = in.line();
  if (tok.size() < 2)
    p.Fail(countLine, tok[0].column, "expected the vertex and face counts (and an edge count)");
  const uint64_t nv = p.Count(tok[0], countLine, "the vertex count");
  const uint64_t nf = p.Count(tok[1], countLine, "the face count");
  if (nv > p.limits().maxVertices)
    p.Fail(countLine, tok[0].column,
           "too many vertices: " + std::to_string(nv) + " (the limit is " +
               std::to_string(p.limits().maxVertices) + ")");
  if (nf > p.limits().maxTriangles)
    p.Fail(countLine, tok[1].column,
           "too many faces: " + std::to_string(nf) + " (the limit is " +
               std::to_string(p.limits().maxTriangles) + ")");
  m.vertices.reserve(nv);
  for (uint64_t i = 0; i < nv; ++i) {
    nextNonEmpty(("vertex " + std::to_string(i) + " of " + std::to_string(nv)).c_str());
    const int line = in.line();
    if (tok.size() < 3)
      p.Fail(line, tok.back().column + int(tok.back().text.size()),
             "expected three vertex coordinates");
    Vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = p.Number(tok[k], line, "a vertex coordinate");
    p.AddVertex(m, v, line, tok[0].column);
  }
  std::vector<uint32_t> poly;
  for (uint64_t i = 0; i < nf; ++i) {
    nextNonEmpty(("face " + std::to_string(i) + " of " + std::to_string(nf)).c_str());
    const int line = in.line();
    const uint64_t n = p.Count(tok[0], line, "the face's vertex count");
    if (n < 3) p.Fail(line, tok[0].column, "expected a face with at least 3 vertices");
    if (tok.size() < n + 1)
      p.Fail(line, tok.back().column + int(tok.back().text.size()),
             "expected " + std::to_string(n) + " vertex indices, found " +
                 std::to_string(tok.size() - 1));
    poly.clear();
    for (uint64_t k = 1; k <= n; ++k) {
      const uint64_t idx = p.Count(tok[k], line, "a vertex index");
      if (idx >= nv)
        p.Fail(line, tok[k].column,
               "vertex index " + std::to_string(idx) + " is out of range (" + std::to_string(nv) +
                   " vertices)");
      poly.push_back(uint32_t(idx));
    }
    // Anything after the indices is a face colour: ignored.
    p.AddPolygon(m, poly, line, tok[0].column);
  }
  return m;
}

// ---- STL
// -----------------------------------------------------------------------------------------

// Merges vertices with identical coordinates (bitwise, after turning -0 into +0).
class VertexMerger {
 public:
  VertexMerger(PolyMesh& m, const Parser& p) : m_(m), p_(p) {}
  uint32_t Add(Vec3 v, int line, int column) {
    v = v + Vec3::Zero();  // -0 + 0 = +0
    Key k;
    std::memcpy(k.bits, v.data(), sizeof(k.bits));
    auto [it, inserted] = map_.emplace(k, uint32_t(m_.vertices.size()));
    if (inserted) p_.AddVertex(m_, v, line, column);
    return it->second;
  }

 private:
  struct Key {
    uint64_t bits[3];
    bool operator==(const Key& o) const {
      return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2];
    }
  };
  struct Hash {
    size_t operator()(const Key& k) const {
      uint64_t h = 1469598103934665603ull;
      for (uint64_t b : k.bits) h = (h ^ b) * 1099511628211ull + (h >> 29);
      return size_t(h);
    }
  };
  PolyMesh& m_;
  const Parser& p_;
  std::unordered_map<Key, uint32_t, Hash> map_;
};

PolyMesh ParseStlAscii(std::string_view data, const Parser& p) {
  PolyMesh m;
  VertexMerger merge(m, p);
  LineReader in(data, 0);
  std::vector<Token> tok;
  // Token stream over lines, so a keyword may sit anywhere on its line.
  size_t k = 0;
  int line = 0;
  auto next = [&](const char* expected) -> const Token& {
    while (k >= tok.size()) {
      if (!in.Next(tok))
        p.Fail(in.line() + 1, 1, std::string("unexpected end of file: expected ") + expected);
      k = 0;
      line = in.line();
    }
    return tok[k++];
  };
  auto expect = [&](std::string_view word) {
    const Token& t = next(("'" + std::string(word) + "'").c_str());
    if (t.text != word)
      p.Fail(line, t.column, "expected '" + std::string(word) + "', found " + Quote(t.text));
  };
  auto atEnd = [&]() {
    while (k >= tok.size()) {
      if (!in.Next(tok)) return true;
      k = 0;
      line = in.line();
    }
    return false;
  };
  expect("solid");
  // The solid's name: the rest of the line.
  k = tok.size();
  for (;;) {
    const Token& t = next("'facet' or 'endsolid'");
    if (t.text == "endsolid") {
      k = tok.size();  // the name
      if (atEnd()) break;
      expect("solid");  // another solid in the same file
      k = tok.size();
      continue;
    }
    if (t.text != "facet")
      p.Fail(line, t.column, "expected 'facet' or 'endsolid', found " + Quote(t.text));
    expect("normal");
    for (int i = 0; i < 3; ++i) p.Number(next("a normal component"), line, "a normal component");
    expect("outer");
    expect("loop");
    std::array<uint32_t, 3> tri;
    for (int v = 0; v < 3; ++v) {
      expect("vertex");
      const int vline = line;
      const int vcol = tok[k - 1].column;
      Vec3 x;
      for (int i = 0; i < 3; ++i)
        x[i] = p.Number(next("a vertex coordinate"), line, "a vertex coordinate");
      tri[v] = merge.Add(x, vline, vcol);
    }
    expect("endloop");
    expect("endfacet");
    if (m.triangles.size() >= p.limits().maxTriangles)
      p.Fail(line, 1,
             "too many triangles (the limit is " + std::to_string(p.limits().maxTriangles) + ")");
    m.triangles.push_back(tri);
  }
  return m;
}

uint32_t ReadU32(const unsigned char* b) {
  return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
}
float ReadF32(const unsigned char* b) {
  const uint32_t u = ReadU32(b);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

PolyMesh ParseStlBinary(std::string_view data, const Parser& p) {
  auto fail = [&](size_t offset, const std::string& msg) {
    p.Fail(0, 0, "binary STL, byte " + std::to_string(offset) + ": " + msg);
  };
  if (data.size() < 84)
    fail(data.size(),
         "truncated: expected an 80-byte header and a 4-byte triangle count, the file "
         "has " +
             std::to_string(data.size()) + " bytes");
  const auto* b = reinterpret_cast<const unsigned char*>(data.data());
  const uint64_t n = ReadU32(b + 80);
  if (n > p.limits().maxTriangles)
    fail(80, "too many triangles: " + std::to_string(n) + " (the limit is " +
                 std::to_string(p.limits().maxTriangles) + ")");
  const uint64_t need = 84 + 50 * n;
  if (data.size() < need)
    fail(data.size(), "truncated: " + std::to_string(n) + " triangles need " +
                          std::to_string(need) + " bytes, the file has " +
                          std::to_string(data.size()));
  if (data.size() > need)
    fail(need, "expected the end of the file after " + std::to_string(n) + " triangles, found " +
                   std::to_string(data.size() - need) + " more bytes");
  PolyMesh m;
  VertexMerger merge(m, p);
  m.triangles.reserve(n);
  for (uint64_t i = 0; i < n; ++i) {
    const size_t base = 84 + 50 * i;
    std::array<uint32_t, 3> tri;
    for (int v = 0; v < 3; ++v) {
      const size_t off = base + 12 + 12 * v;
      Vec3 x;
      for (int c = 0; c < 3; ++c) {
        x[c] = ReadF32(b + off + 4 * c);
        if (!std::isfinite(x[c]))
          fail(off + 4 * c,
               "expected a finite vertex coordinate (triangle " + std::to_string(i) + ")");
      }
      tri[v] = merge.Add(x, 0, 0);
    }
    m.triangles.push_back(tri);
  }
  return m;
}

// Binary when the size matches the triangle count exactly (some binary headers begin with
// "solid" too); ASCII when it begins with "solid"; otherwise binary, whose checks then report.
bool LooksBinaryStl(std::string_view data) {
  if (data.size() >= 84) {
    const uint64_t n = ReadU32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
    if (data.size() == 84 + 50 * n) return true;
  }
  size_t i = 0;
  while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
  return data.substr(i, 5) != "solid";
}

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

MeshFormat MeshFormatFromPath(const std::string& path) {
  const size_t dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : Lower(path.substr(dot));
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".stl") return MeshFormat::kStl;
  throw InputError(path, 0, 0,
                   "unknown mesh format '" + ext + "': expected a .obj, .off or .stl file");
}

PolyMesh ParseMesh(std::string_view data, MeshFormat format, const std::string& name,
                   const MeshLimits& limits) {
  const Parser p(name, limits);
  PolyMesh m;
  switch (format) {
    case MeshFormat::kObj:
      m = ParseObj(data, p);
      break;
    case MeshFormat::kOff:
      m = ParseOff(data, p);
      break;
    case MeshFormat::kStl:
      m = LooksBinaryStl(data) ? ParseStlBinary(data, p) : ParseStlAscii(data, p);
      break;
  }
  if (m.triangles.empty()) throw InputError(name, 0, 0, "the file holds no triangles");
  return m;
}

PolyMesh LoadMesh(const std::string& path, const MeshLimits& limits) {
  const MeshFormat format = MeshFormatFromPath(path);
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw InputError(path, 0, 0, "cannot open the file: " + std::string(std::strerror(errno)));
  // Read in chunks against the size limit: a hostile path (a device, a growing file) must not
  // exhaust memory before the parser's own limits apply.
  std::string data;
  char buf[1 << 16];
  while (f.read(buf, sizeof buf) || f.gcount() > 0) {
    if (data.size() + static_cast<uint64_t>(f.gcount()) > limits.maxFileBytes)
      throw InputError(path, 0, 0,
                       "the file is larger than the limit of " +
                           std::to_string(limits.maxFileBytes) +
                           " bytes (MeshLimits::maxFileBytes)");
    data.append(buf, static_cast<size_t>(f.gcount()));
  }
  if (f.bad()) throw InputError(path, 0, 0, "cannot read the file");
  return ParseMesh(data, format, path, limits);
}

std::shared_ptr<Mesh> LoadSolidMesh(const std::string& path, const MeshLimits& limits) {
  PolyMesh m = LoadMesh(path, limits);
  try {
    return std::make_shared<Mesh>(std::move(m));
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, 0, std::string("not a closed solid: ") + e.what());
  }
}

// ---- Writers
// -------------------------------------------------------------------------------------

namespace {
void WriteCoords(std::ostream& out, const Vec3& v) { out << v.x() << ' ' << v.y() << ' ' << v.z(); }
}  // namespace

void WriteObj(const PolyMesh& mesh, std::ostream& out) {
  out << std::setprecision(17);
  for (const Vec3& v : mesh.vertices) {
    out << "v ";
    WriteCoords(out, v);
    out << '\n';
  }
  for (const auto& t : mesh.triangles)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

void WriteOff(const PolyMesh& mesh, std::ostream& out) {
  out << std::setprecision(17) << "OFF\n"
      << mesh.vertices.size() << ' ' << mesh.triangles.size() << " 0\n";
  for (const Vec3& v : mesh.vertices) {
    WriteCoords(out, v);
    out << '\n';
  }
  for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

void WriteStlAscii(const PolyMesh& mesh, std::ostream& out, const std::string& solidName) {
  out << std::setprecision(17) << "solid " << solidName << '\n';
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    Vec3 n = (b - a).cross(c - a);
    if (n.norm() > 0) n.normalize();
    out << "  facet normal ";
    WriteCoords(out, n);
    out << "\n    outer loop\n";
    for (const Vec3* v : {&a, &b, &c}) {
      out << "      vertex ";
      WriteCoords(out, *v);
      out << '\n';
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << solidName << '\n';
}

void WriteStlBinary(const PolyMesh& mesh, std::ostream& out) {
  char header[80] = {};
  std::snprintf(header, sizeof header, "binary STL written by csgrt");
  out.write(header, 80);
  auto u32 = [&](uint32_t u) {
    const unsigned char b[4] = {static_cast<unsigned char>(u), static_cast<unsigned char>(u >> 8),
                                static_cast<unsigned char>(u >> 16),
                                static_cast<unsigned char>(u >> 24)};
    out.write(reinterpret_cast<const char*>(b), 4);
  };
  auto f32 = [&](double d) {
    const float f = float(d);
    uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(u);
  };
  u32(uint32_t(mesh.triangles.size()));
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    Vec3 n = (b - a).cross(c - a);
    if (n.norm() > 0) n.normalize();
    for (const Vec3* v : {static_cast<const Vec3*>(&n), &a, &b, &c})
      for (int i = 0; i < 3; ++i) f32((*v)[i]);
    out.write("\0\0", 2);
  }
}

void SaveMesh(const PolyMesh& mesh, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path);
  switch (MeshFormatFromPath(path)) {
    case MeshFormat::kObj:
      WriteObj(mesh, f);
      break;
    case MeshFormat::kOff:
      WriteOff(mesh, f);
      break;
    case MeshFormat::kStl:
      WriteStlBinary(mesh, f);
      break;
  }
  if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace csgrt
