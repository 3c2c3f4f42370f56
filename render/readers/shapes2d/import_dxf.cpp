// import() of a DXF file as OpenSCAD 2021.01 reads it (src/dxfdata.cc there): dxflib parses the
// file; what becomes geometry, and how, follows OpenSCAD, quirks included, so that an extrusion
// of the result matches the STL openscad exports.
//
//   LINE, LWPOLYLINE (closed flag; bulges ignored: OpenSCAD draws them straight), CIRCLE, ARC,
//   ELLIPSE and INSERT of a BLOCK are read; any other entity (POLYLINE, SPLINE, TEXT, ...) is
//   dropped with one warning per kind, as OpenSCAD warns. DIMENSION is silently skipped.
//   Every end point is snapped to OpenSCAD's 1/1024 grid (to an existing neighbour cell first),
//   segments are chained into paths through shared grid cells in OpenSCAD's order, and open
//   chains are closed (OpenSCAD closes them). The paths are filled even-odd.
#include <dxflib/dl_creationadapter.h>
#include <dxflib/dl_dxf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <unordered_map>

#include "csg/base/input_error.h"
#include "render/readers/shapes2d/import2d.h"

namespace csgrt {
namespace {

constexpr double kGridCoarse = 1.0 / 1024;  // OpenSCAD's GRID_COARSE (binary, near 0.001)

// OpenSCAD's Grid2d: a point lands in its own cell, or in the nearest (Manhattan) existing
// neighbour cell, so that ends closer than a cell join.
class SnapGrid {
 public:
  struct Key {
    int64_t x, y;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return std::hash<int64_t>()(k.x) * 1000003u ^ std::hash<int64_t>()(k.y);
    }
  };

  // Moves p onto its cell and returns the cell's line list (created if new).
  std::vector<int>& Align(Vec2& p) {
    int64_t ix = static_cast<int64_t>(std::round(p.x() / kGridCoarse));
    int64_t iy = static_cast<int64_t>(std::round(p.y() / kGridCoarse));
    if (!cells_.count({ix, iy})) {
      int64_t dist = 10, bx = ix, by = iy;
      for (int64_t jx = ix - 1; jx <= ix + 1; ++jx)
        for (int64_t jy = iy - 1; jy <= iy + 1; ++jy) {
          if (!cells_.count({jx, jy})) continue;
          const int64_t d = std::llabs(ix - jx) + std::llabs(iy - jy);
          if (d < dist) dist = d, bx = jx, by = jy;
        }
      ix = bx, iy = by;
    }
    p = Vec2(ix * kGridCoarse, iy * kGridCoarse);
    return cells_[{ix, iy}];
  }
  bool Eq(Vec2 a, Vec2 b) {
    Align(a);
    Align(b);
    return std::fabs(a.x() - b.x()) < kGridCoarse && std::fabs(a.y() - b.y()) < kGridCoarse;
  }

 private:
  std::unordered_map<Key, std::vector<int>, KeyHash> cells_;
};

struct Line {
  Vec2 p[2];
  int srcLine = 0;  // where in the DXF file it came from
  bool disabled = false;
};

// The entity state OpenSCAD carries while it reads: section, block and the entity's own layer.
struct Context {
  bool inEntities = false, inBlocks = false;
  std::string block;  // the BLOCK being defined (empty: none)
  std::string type, name, layer;
  int line = 0;  // the entity's "0" line
};

class Reader : public DL_CreationAdapter {
 public:
  explicit Reader(const Import2DSpec& spec) : spec_(spec) {}

  // Every group passes here before dxflib acts on it: count lines (two per group), check the
  // numbers dxflib would read without checking, and keep OpenSCAD's section/block state.
  void processCodeValuePair(unsigned int code, const std::string& value) override {
    if (!error_.empty()) return;
    FlushPolyline();
    const int line = 2 * pairs_ + 1;
    ++pairs_;
    if (IsRealCode(code)) CheckNumber(code, value, line, true);
    if (IsIntCode(code)) CheckNumber(code, value, line, false);
    if (code == 0) {
      active_ = cur_;  // dxflib now finishes the previous entity: it sees its context
      FinishEntity(cur_);
      Context next;
      next.inEntities = cur_.inEntities;
      next.inBlocks = cur_.inBlocks;
      next.block = cur_.block;
      next.type = value;
      next.line = line;
      cur_ = next;
      if (value == "EOF") sawEof_ = true;
    } else if (code == 2) {
      cur_.name = value;
    } else if (code == 8) {
      cur_.layer = value;
    }
  }

  void addLine(const DL_LineData& d) override {
    if (active_.type != "LINE") return;
    AddLine(Pt(d.x1, d.y1), Pt(d.x2, d.y2), active_);
  }

  void addPolyline(const DL_PolylineData& d) override {
    FlushPolyline();
    if (active_.type != "LWPOLYLINE") return;  // POLYLINE is unsupported in OpenSCAD 2021
    pending_ = true;
    pendingClosed_ = (d.flags & 1) != 0;
    pendingCtx_ = active_;
    pendingVerts_.clear();
  }
  void addVertex(const DL_VertexData& d) override {
    if (!pending_) return;
    if (d.bulge != 0 && !warnedBulge_) {
      warnedBulge_ = true;
      Warn(pendingCtx_.line,
           "LWPOLYLINE bulge ignored: OpenSCAD 2021 draws bulged segments straight");
    }
    pendingVerts_.push_back(Pt(d.x, d.y));
  }

  void addCircle(const DL_CircleData& d) override {
    if (active_.type != "CIRCLE") return;
    const double r = Radius(d.radius);
    const Vec2 c = Pt(d.cx, d.cy);
    const int n = Fragments(r);
    for (int i = 0; i < n; ++i) {
      const double a1 = 360.0 * i / n, a2 = 360.0 * (i + 1) / n;
      AddLine(c + r * Dir(a1), c + r * Dir(a2), active_);
    }
  }

  void addArc(const DL_ArcData& d) override {
    if (active_.type != "ARC") return;
    const double r = Radius(d.radius);
    const Vec2 c = Pt(d.cx, d.cy);
    double start = d.angle1, stop = d.angle2;
    while (start > stop) stop += 360.0;
    const double sweep = stop - start;
    const int n = static_cast<int>(std::ceil(Fragments(r) * sweep / 360));
    for (int i = 0; i < n; ++i) {
      const double a1 = start + sweep * i / n, a2 = start + sweep * (i + 1) / n;
      AddLine(c + r * Dir(a1), c + r * Dir(a2), active_);
    }
  }

  void addEllipse(const DL_EllipseData& d) override {
    if (active_.type != "ELLIPSE") return;
    // OpenSCAD reads the major axis end (a vector) like a point, origin and all, and scales the
    // axis ratio like a radius: both reproduced, so that its STL is matched.
    if (!active_.inBlocks && (spec_.scale != 1 || spec_.origin != Vec2::Zero()) &&
        !warnedEllipse_) {
      warnedEllipse_ = true;
      Warn(active_.line,
           "ELLIPSE with origin or scale: read as OpenSCAD 2021 reads it (axis shifted by the "
           "origin, axis ratio scaled)");
    }
    const Vec2 center = Pt(d.cx, d.cy);
    const Vec2 ce = Pt(d.mx, d.my);
    const double rMajor = std::sqrt(ce.x() * ce.x() + ce.y() * ce.y());
    double cosval = std::clamp(ce.x() / rMajor, -1.0, 1.0);
    double rot = std::acos(cosval);
    if (ce.y() < 0.0) rot = 2 * M_PI - rot;
    const double rMinor = rMajor * Radius(d.ratio);
    double start = d.angle1, stop = d.angle2;
    while (start > stop) stop += 2 * M_PI;
    const double sweep = stop - start;
    const int n = static_cast<int>(std::ceil(Fragments(rMajor) * sweep / (2 * M_PI)));
    Vec2 prev = Vec2::Zero();
    for (int i = 0; i <= n; ++i) {
      const double a = start + sweep * i / n;
      const Vec2 p2(std::cos(a) * rMajor, std::sin(a) * rMinor);
      const Vec2 q(std::cos(rot) * p2.x() - std::sin(rot) * p2.y() + center.x(),
                   std::sin(rot) * p2.x() + std::cos(rot) * p2.y() + center.y());
      if (i > 0) AddLine(prev, q, active_);
      prev = q;
    }
  }

  void addInsert(const DL_InsertData& d) override {
    if (active_.type != "INSERT") return;
    if ((d.cols > 1 || d.rows > 1) && !warnedArray_) {
      warnedArray_ = true;
      Warn(active_.line, "INSERT rows/columns ignored, as OpenSCAD 2021 ignores them");
    }
    const auto it = blocks_.find(d.name);
    if (it == blocks_.end()) return;
    const Vec2 at = Pt(d.ipx, d.ipy);
    const double s = active_.inBlocks ? 1.0 : spec_.scale;
    const double ca = OpenScadCosDegrees(d.angle), sa = OpenScadSinDegrees(d.angle);
    const std::vector<Line> copy = it->second;  // a block may insert into itself
    for (const Line& l : copy) {
      Vec2 q[2];
      for (int j = 0; j < 2; ++j) {
        const double lx = l.p[j].x() * d.sx, ly = l.p[j].y() * d.sy;
        q[j] = Vec2((ca * lx - sa * ly) * s + at.x(), (sa * lx + ca * ly) * s + at.y());
      }
      AddLine(q[0], q[1], active_);
    }
  }

  void Finish(const std::string& file) {
    FlushPolyline();  // the last entity (EOF) is never finished, as in OpenSCAD
    if (!sawEof_) throw InputError(file, 2 * pairs_, 0, "DXF file ends without an EOF group");
    for (const auto& [type, u] : unsupported_) {
      std::string msg = "unsupported DXF entity '" + type + "' (" + std::to_string(u.count) +
                        (u.count == 1 ? " time" : " times") + ") dropped, as OpenSCAD drops it";
      warnings_.push_back({SourceLoc{file, u.line, 0}, msg});
    }
  }

  std::vector<Line> lines_;
  SnapGrid grid_;
  std::vector<std::pair<int, std::string>> pendingWarnings_;
  std::vector<std::pair<SourceLoc, std::string>> warnings_;
  int errorLine_ = 0;
  std::string error_;

 private:
  static bool IsRealCode(unsigned c) {
    return (c >= 10 && c <= 59) || (c >= 110 && c <= 149) || (c >= 210 && c <= 239) ||
           (c >= 1010 && c <= 1059);
  }
  static bool IsIntCode(unsigned c) {
    return (c >= 60 && c <= 99) || (c >= 170 && c <= 179) || (c >= 270 && c <= 289) ||
           (c >= 370 && c <= 389) || (c >= 400 && c <= 409) || (c >= 1060 && c <= 1071);
  }
  void CheckNumber(unsigned code, const std::string& raw, int line, bool real) {
    if (!error_.empty()) return;
    std::string v = raw;
    std::replace(v.begin(), v.end(), ',', '.');  // dxflib's own reading of a decimal comma
    const char* b = v.c_str();
    char* end = nullptr;
    if (real) {
      const double x = std::strtod(b, &end);
      if (end != b && !std::isfinite(x)) end = const_cast<char*>(b);
    } else {
      std::strtol(b, &end, 10);
    }
    while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
    if (end == b || (end && *end)) {
      error_ = "group " + std::to_string(code) + ": '" + raw + "' is not " +
               (real ? "a number" : "an integer");
      errorLine_ = line + 1;  // reported once dxflib is done (throwing through it leaks)
    }
  }

  // The end of an entity in OpenSCAD's reading: section and block changes, unsupported kinds.
  void FinishEntity(const Context& e) {
    if (e.type == "SECTION") {
      cur_.inEntities = e.name == "ENTITIES";
      cur_.inBlocks = e.name == "BLOCKS";
    } else if (e.type == "BLOCK") {
      cur_.block = e.name;
    } else if (e.type == "ENDBLK") {
      cur_.block.clear();
    } else if (e.type.empty() || e.type == "ENDSEC" || e.type == "EOF" || e.type == "DIMENSION" ||
               e.type == "LINE" || e.type == "LWPOLYLINE" || e.type == "CIRCLE" ||
               e.type == "ARC" || e.type == "ELLIPSE" || e.type == "INSERT") {
    } else if (e.inBlocks || (e.inEntities && LayerMatches(e))) {
      auto& u = unsupported_[e.type];
      if (u.count++ == 0) u.line = e.line;
    }
  }
  bool LayerMatches(const Context& e) const {
    return spec_.layer.empty() || spec_.layer == e.layer;
  }

  void FlushPolyline() {
    if (!pending_) return;
    pending_ = false;
    const int n = static_cast<int>(pendingVerts_.size());
    for (int i = 1; i < n; ++i) AddLine(pendingVerts_[i - 1], pendingVerts_[i], pendingCtx_);
    if (pendingClosed_ && n > 0) AddLine(pendingVerts_[n - 1], pendingVerts_[0], pendingCtx_);
  }

  // A point as OpenSCAD stores it: raw in a block, else shifted by origin and scaled.
  Vec2 Pt(double x, double y) const {
    if (active_.inBlocks) return Vec2(x, y);
    return (Vec2(x, y) - spec_.origin) * spec_.scale;
  }
  double Radius(double r) const { return active_.inBlocks ? r : r * spec_.scale; }
  static Vec2 Dir(double deg) { return Vec2(OpenScadCosDegrees(deg), OpenScadSinDegrees(deg)); }
  int Fragments(double r) const {
    if (spec_.maxDeviation > 0) {
      // Enough chords for a sagitta within maxDeviation (a block's curves at the import scale).
      const double rr = std::fabs(r) * (active_.inBlocks ? std::fabs(spec_.scale) : 1.0);
      if (rr <= spec_.maxDeviation) return 3;
      return std::max(3,
                      static_cast<int>(std::ceil(M_PI / std::acos(1 - spec_.maxDeviation / rr))));
    }
    return OpenScadFragments(r, spec_.res);
  }

  void AddLine(Vec2 a, Vec2 b, const Context& c) {
    if (!error_.empty()) return;
    if (!c.inEntities && !c.inBlocks) return;
    if (c.inEntities && !LayerMatches(c)) return;
    grid_.Align(a);
    grid_.Align(b);
    // OpenSCAD files block lines in the grid under the global line count too; reproduced, as
    // it decides where open chains start.
    grid_.Align(a).push_back(static_cast<int>(lines_.size()));
    grid_.Align(b).push_back(static_cast<int>(lines_.size()));
    Line l;
    l.p[0] = a, l.p[1] = b, l.srcLine = c.line;
    if (c.inEntities) lines_.push_back(l);
    if (c.inBlocks && !c.block.empty()) blocks_[c.block].push_back(l);
  }

  void Warn(int line, std::string msg) { pendingWarnings_.push_back({line, std::move(msg)}); }

  const Import2DSpec& spec_;
  int pairs_ = 0;
  bool sawEof_ = false;
  Context cur_, active_;
  std::unordered_map<std::string, std::vector<Line>> blocks_;
  bool pending_ = false, pendingClosed_ = false;
  Context pendingCtx_;
  std::vector<Vec2> pendingVerts_;
  struct Unsupported {
    int count = 0, line = 0;
  };
  std::map<std::string, Unsupported> unsupported_;
  bool warnedBulge_ = false, warnedEllipse_ = false, warnedArray_ = false;
};

// OpenSCAD's chaining: open chains first (from a line end no other enabled line shares), then
// closed ones, each followed through the grid cell of its current end.
Paths2 ChainLines(std::vector<Line>& lines, SnapGrid& grid, int* firstOpenLine) {
  struct Chain {
    std::vector<Vec2> pts;
    bool closed = false;
  };
  std::vector<Chain> chains;
  std::map<int, int> enabled;
  for (int i = 0; i < static_cast<int>(lines.size()); ++i) enabled[i] = i;
  const int nLines = static_cast<int>(lines.size());
  auto follow = [&](Chain& ch, int cur, int pt) {
    ch.pts.push_back(lines[cur].p[pt]);
    while (true) {
      const Vec2 ref = lines[cur].p[!pt];
      ch.pts.push_back(ref);
      lines[cur].disabled = true;
      enabled.erase(cur);
      Vec2 r = ref;
      const std::vector<int> lv = grid.Align(r);
      bool found = false;
      for (int k : lv) {
        if (k >= nLines || lines[k].disabled) continue;
        if (grid.Eq(ref, lines[k].p[0])) {
          cur = k, pt = 0, found = true;
          break;
        }
        if (grid.Eq(ref, lines[k].p[1])) {
          cur = k, pt = 1, found = true;
          break;
        }
      }
      if (!found) break;
    }
  };
  while (!enabled.empty()) {
    int start = -1, startPt = 0;
    for (const auto& [idx, _] : enabled) {
      for (int j = 0; j < 2 && start < 0; ++j) {
        Vec2 p = lines[idx].p[j];
        bool shared = false;
        for (int k : grid.Align(p))
          if (k != idx && (k >= nLines || !lines[k].disabled)) shared = true;
        if (!shared) start = idx, startPt = j;
      }
      if (start >= 0) break;
    }
    if (start < 0) break;
    if (*firstOpenLine == 0) *firstOpenLine = std::max(1, lines[start].srcLine);
    chains.emplace_back();
    follow(chains.back(), start, startPt);
  }
  while (!enabled.empty()) {
    chains.emplace_back();
    chains.back().closed = true;
    follow(chains.back(), enabled.begin()->second, 0);
  }
  // As OpenSCAD's toPolygon2d: a closed chain loses its first point (the repeated one), an open
  // chain keeps all (and is closed by the fill).
  Paths2 out;
  for (const Chain& ch : chains) {
    std::vector<Vec2> path(ch.pts.rbegin(), ch.pts.rend() - (ch.closed ? 1 : 0));
    if (!path.empty()) out.push_back(std::move(path));
  }
  return out;
}

}  // namespace

Import2DResult ImportDxf(const Import2DSpec& spec) {
  CheckImportFile(spec, "DXF");
  Reader reader(spec);
  DL_Dxf dxf;
  // The FILE reader: dxflib's stream reader does not report code/value pairs.
  if (!dxf.in(spec.path, &reader)) throw InputError(spec.path, 0, 0, "cannot open DXF file");
  if (!reader.error_.empty()) throw InputError(spec.path, reader.errorLine_, 0, reader.error_);
  reader.Finish(spec.path);

  Import2DResult result;
  result.fill = FillRule::kEvenOdd;  // OpenSCAD sanitizes an import even-odd
  for (auto& [line, msg] : reader.pendingWarnings_)
    result.warnings.push_back({SourceLoc{spec.path, line, 0}, msg});
  for (auto& w : reader.warnings_) result.warnings.push_back(w);
  int firstOpen = 0;
  result.paths = ChainLines(reader.lines_, reader.grid_, &firstOpen);
  if (firstOpen > 0)
    result.warnings.push_back({SourceLoc{spec.path, firstOpen, 0},
                               "open outline closed by a straight edge, as OpenSCAD closes it"});
  return result;
}

}  // namespace csgrt
