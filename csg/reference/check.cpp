#include "csg/reference/check.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "csg/base/output_file.h"
#include "csg/reference/plot_script.h"
#include "csg/tree.h"

namespace csgrt::reference {

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The t-window of r inside box b (empty when it misses).
TRange Window(const Ray& r, const Bounds3& b) {
  TRange w{-kInf, kInf};
  for (int i = 0; i < 3; ++i) {
    if (r.d[i] == 0) {
      if (r.o[i] < b.lo[i] || r.o[i] > b.hi[i]) return TRange{1, 0};
      continue;
    }
    double t0 = (b.lo[i] - r.o[i]) / r.d[i], t1 = (b.hi[i] - r.o[i]) / r.d[i];
    if (t0 > t1) std::swap(t0, t1);
    w.min = std::max(w.min, t0);
    w.max = std::min(w.max, t1);
  }
  return w;
}

// World-space triangles of a scene's leaves, for "is this point within delta of a surface".
struct Surfaces {
  std::vector<std::array<Vec3, 3>> tris;

  explicit Surfaces(const PolyScene& s) {
    for (const PolyLeaf& l : s.leaves) {
      const PolyMesh& m = l.mesh->polymesh();
      for (const auto& t : m.triangles)
        tris.push_back({l.worldFromObject.Point(m.vertices[t[0]]),
                        l.worldFromObject.Point(m.vertices[t[1]]),
                        l.worldFromObject.Point(m.vertices[t[2]])});
    }
  }

  // Distance from p to triangle abc: to its plane when p projects inside, else to the nearest
  // edge. (Ericson's barycentric closest-point form loses ~1e-13 to cancellation on the long thin
  // facets of a cylinder, more than the rounding bound we compare with.)
  static double SegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + s * ab)).norm();
  }
  static double Distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a);
    if (n.squaredNorm() > 0 && (b - a).cross(p - a).dot(n) >= 0 &&
        (c - b).cross(p - b).dot(n) >= 0 && (a - c).cross(p - c).dot(n) >= 0)
      return std::abs(n.normalized().dot(p - a));
    return std::min({SegmentDistance(p, a, b), SegmentDistance(p, b, c), SegmentDistance(p, c, a)});
  }

  bool Within(const Vec3& p, double delta) const {
    for (const auto& t : tris)
      if (Distance(p, t[0], t[1], t[2]) <= delta) return true;
    return false;
  }
};

// Compares two answers piece by piece of their symmetric difference. A piece is
//   excused when an end is unconditioned: rounding / cos there exceeds the window's length
//     (cos = 0: the ray lies in the face's plane);
//   within tolerance when its length is at most band / cos at each of its two ends;
//   excused (left out of the statistics, counted) when longer but its midpoint lies within the
//     rounding bound of a leaf surface: the ray runs along a face, where a perturbation of the
//     rounding bound flips the answer (ill-conditioned, not wrong);
//   within the band when its midpoint lies within band of a leaf surface (band > rounding: the
//     tessellation's exclusion band);
//   else a disagreement.
struct Comparer {
  const Surfaces* surfaces;
  double rounding;
  double band;  // >= rounding
  size_t excused = 0;

  RayComparison operator()(const RaySpans& a, const RaySpans& b, const Ray& r, TRange window) {
    RayComparison c;
    const double len = r.d.norm();
    const double windowLength = (window.max - window.min) * len;
    SetDifference(a, b, pieces_);
    SetDifference(b, a, other_);
    pieces_.insert(pieces_.end(), other_.begin(), other_.end());
    bool excusedHere = false;
    for (const RaySpan& p : pieces_) {
      const double l = (p.tOut - p.tIn) * len;
      // An end so close to parallel to its face that rounding alone could move it anywhere in
      // the window (cos = 0: the ray lies in the face's plane) is unconditioned.
      if (rounding / p.cosIn >= windowLength || rounding / p.cosOut >= windowLength) {
        excusedHere = true;
        continue;
      }
      bool ok = l <= band / p.cosIn + band / p.cosOut;
      if (!ok) {
        const Vec3 mid = r.At(0.5 * (p.tIn + p.tOut));
        if (surfaces->Within(mid, rounding)) {
          excusedHere = true;
          continue;
        }
        ok = band > rounding && surfaces->Within(mid, band);
      }
      c.symdiff += l;
      c.longestPiece = std::max(c.longestPiece, l);
      c.disagree |= !ok;
    }
    excused += excusedHere;
    return c;
  }

  RaySpans pieces_ = {}, other_ = {};  // scratch, reused across rays
};

double ConditionNumber(const Transform& t) {
  const Mat3 m = t.Matrix().topLeftCorner<3, 3>(), inv = t.InverseMatrix().topLeftCorner<3, 3>();
  return m.lpNorm<Eigen::Infinity>() * inv.lpNorm<Eigen::Infinity>();
}

// Statistics of one method against one reference over all rays.
struct Tally {
  size_t rays = 0, disagree = 0;
  double maxPiece = 0, sumSymdiff = 0;
  void Add(const RayComparison& c) {
    ++rays;
    disagree += c.disagree;
    maxPiece = std::max(maxPiece, c.longestPiece);
    sumSymdiff += c.symdiff;
  }
  double Mean() const { return rays ? sumSymdiff / double(rays) : 0; }
};

// csgrt's spans for every ray; the seconds cover compiling the tree and the queries.
std::vector<RaySpans> CsgrtSpans(const Node& root, const std::vector<Ray>& rays,
                                 const std::vector<TRange>& windows, double* seconds) {
  const auto t0 = Clock::now();
  CsgTree tree(root);
  EvalScratch scratch;
  std::vector<SpanList> lists(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) tree.Spans(rays[i], windows[i], lists[i], scratch);
  *seconds += Since(t0);
  std::vector<RaySpans> out(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) ToRaySpans(tree, rays[i], lists[i], out[i]);
  return out;
}

}  // namespace

bool CheckReport::PolyhedralAgrees() const {
  for (const CheckRow& r : rows)
    if (r.method == "csgrt-polyhedral" && r.disagreeingRays > 0) return false;
  return true;
}

std::vector<Ray> MakeCheckRays(const std::vector<const PolyScene*>& scenes, const Bounds3& window,
                               size_t count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss;
  auto randomDir = [&] {
    Vec3 d;
    do d = Vec3(gauss(rng), gauss(rng), gauss(rng));
    while (!(d.norm() > 1e-3));
    return d.normalized();
  };
  const Vec3 centre = window.Center();
  const double far = window.Diagonal().norm();  // 2 radii: origins start outside the window
  auto aimed = [&](const Vec3& target, const Vec3& d) { return Ray{target - far * d, d}; };

  // Leaves with at least one triangle; edge neighbours for the silhouettes.
  struct LeafRef {
    const PolyLeaf* leaf;
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> edgeToTriangle;  // directed edge
  };
  std::vector<LeafRef> leaves;
  for (const PolyScene* s : scenes)
    for (const PolyLeaf& l : s->leaves) {
      if (l.mesh->polymesh().triangles.empty()) continue;
      LeafRef ref{&l, {}};
      const auto& tris = l.mesh->polymesh().triangles;
      for (uint32_t t = 0; t < tris.size(); ++t)
        for (int k = 0; k < 3; ++k) ref.edgeToTriangle[{tris[t][k], tris[t][(k + 1) % 3]}] = t;
      leaves.push_back(std::move(ref));
    }

  std::vector<Ray> rays;
  rays.reserve(count);
  size_t attempts = 0;
  while (rays.size() < count && attempts++ < 20 * count + 100) {
    const size_t kind = leaves.empty() ? 0 : rays.size() % 10;
    if (kind < 5) {  // uniformly random through the window
      const Vec3 target =
          window.lo + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(window.Diagonal());
      rays.push_back(aimed(target, randomDir()));
      continue;
    }
    const LeafRef& ref = leaves[rng() % leaves.size()];
    const PolyMesh& m = ref.leaf->mesh->polymesh();
    const Transform& w = ref.leaf->worldFromObject;
    const auto& tri = m.triangles[rng() % m.triangles.size()];
    const int k = int(rng() % 3);
    const Vec3 a = w.Point(m.vertices[tri[k]]), b = w.Point(m.vertices[tri[(k + 1) % 3]]),
               c = w.Point(m.vertices[tri[(k + 2) % 3]]);
    const Vec3 n1 = (b - a).cross(c - a).normalized();
    const Vec3 onEdge = a + u01(rng) * (b - a);
    Vec3 target, d;
    switch (kind) {
      case 5:  // through a vertex
        target = a;
        d = randomDir();
        break;
      case 6:  // through an edge
        target = onEdge;
        d = randomDir();
        break;
      case 7: {  // grazing the silhouette at an edge: perpendicular to it and to both normals' mean
        target = onEdge;
        auto it = ref.edgeToTriangle.find({tri[(k + 1) % 3], tri[k]});
        Vec3 n2 = n1;
        if (it != ref.edgeToTriangle.end()) {
          const auto& t2 = m.triangles[it->second];
          const Vec3 p0 = w.Point(m.vertices[t2[0]]), p1 = w.Point(m.vertices[t2[1]]),
                     p2 = w.Point(m.vertices[t2[2]]);
          n2 = (p1 - p0).cross(p2 - p0).normalized();
        }
        d = (b - a).cross(n1 + n2);
        if (!(d.norm() > 0)) d = randomDir();
        d = (rng() % 2 ? 1.0 : -1.0) * d.normalized();
        break;
      }
      case 8: {  // lying in a face's plane
        target = (a + b + c) / 3;
        const Vec3 r = randomDir();
        d = r - r.dot(n1) * n1;
        if (!(d.norm() > 1e-6)) d = (b - a);
        d.normalize();
        break;
      }
      default: {  // along a coordinate axis exactly through a vertex
        target = a;
        d = Vec3::Zero();
        d[int(rng() % 3)] = rng() % 2 ? 1 : -1;
        break;
      }
    }
    if (!window.Contains(target)) continue;  // e.g. a half-space's cut corners
    rays.push_back(aimed(target, d));
  }
  (void)centre;
  return rays;
}

CheckReport RunCheck(const Node& root, const CheckOptions& options, std::ostream* progress) {
  CheckReport report;
  auto say = [&](const std::string& s) {
    if (progress) *progress << s << std::endl;
  };

  // The compared window: the scene's bounds (or, when unbounded, its bounded leaves'),
  // enlarged so no surface lies on the window's faces.
  double analyticSeconds = 0;
  Bounds3 box;
  {
    CsgTree tree(root);
    box = tree.Bounds();
    if (!box.IsFinite()) {
      box = Bounds3();
      for (const CompiledLeaf& l : tree.Leaves())
        if (l.worldBounds.IsFinite()) box.Extend(l.worldBounds);
      if (!box.IsFinite() || box.Empty()) box = Bounds3(Vec3::Constant(-1), Vec3::Constant(1));
    }
    if (box.Empty()) box = Bounds3(Vec3::Constant(-1), Vec3::Constant(1));
  }
  const Vec3 pad = Vec3::Constant(0.05 * std::max(box.Diagonal().maxCoeff(), 1e-300));
  report.window = Bounds3(box.lo - pad, box.hi + pad);

  // Polyhedral scenes per level (timed: their cost goes to both csgrt-polyhedral and nef).
  std::vector<PolyScene> scenes;
  std::vector<double> tessSeconds;
  std::vector<int> skipped;
  size_t skippedFacets = 0;
  for (int level : options.levels) {
    const auto t0 = Clock::now();
    PolyScene scene = Polyhedralize(root, level, LeafChoice::kOnSurface, report.window);
    if (scene.leaves.empty())
      throw std::invalid_argument(
          "reference: the scene has no solid leaf (surfaces such as triangles have no spans and "
          "no volume): there is nothing Nef can represent to check against");
    if (!options.levelsGiven && !scenes.empty() &&
        scene.Facets() > options.defaultLevelFacetBudget) {
      skipped.push_back(level);
      skippedFacets = std::max(skippedFacets, scene.Facets());
      continue;
    }
    scenes.push_back(std::move(scene));
    tessSeconds.push_back(Since(t0));
  }
  if (!skipped.empty()) {
    std::string list;
    for (int l : skipped) list += (list.empty() ? "" : ",") + std::to_string(l);
    report.notes.push_back("default level(s) " + list + " skipped: up to " +
                           std::to_string(skippedFacets) + " leaf triangles, more than " +
                           std::to_string(options.defaultLevelFacetBudget) +
                           " (Nef would take very long); ask for them with --levels");
    say("check: " + report.notes.back());
  }
  std::vector<const PolyScene*> sceneRefs;
  for (const PolyScene& s : scenes) sceneRefs.push_back(&s);

  double kappa = 1;
  for (const PolyScene& s : scenes)
    for (const PolyLeaf& l : s.leaves) kappa = std::max(kappa, ConditionNumber(l.worldFromObject));
  const double radius = 0.5 * report.window.Diagonal().norm();
  report.delta = 64 * kMachineEpsilon * kappa * (report.window.Center().norm() + 3 * radius);

  const std::vector<Ray> rays = MakeCheckRays(sceneRefs, report.window, options.rays, options.seed);
  std::vector<TRange> windows;
  for (const Ray& r : rays) windows.push_back(Window(r, report.window));
  say("check: " + std::to_string(rays.size()) + " rays in " + report.window.ToString());

  const std::vector<RaySpans> analytic = CsgrtSpans(root, rays, windows, &analyticSeconds);
  CheckRow analyticRow;
  analyticRow.method = "csgrt-analytic";
  analyticRow.seconds = analyticSeconds;
  analyticRow.rays = rays.size();
  analyticRow.comparedWith = "-";
  analyticRow.tolerance = report.delta;

  std::vector<CheckRow> polyRows, nefRows;
  for (size_t li = 0; li < scenes.size(); ++li) {
    const PolyScene& scene = scenes[li];
    const int level = scene.level;
    const Surfaces surfaces(scene);

    CheckRow poly;
    poly.method = "csgrt-polyhedral";
    poly.level = level;
    poly.facets = scene.Facets();
    poly.rays = rays.size();
    poly.deviation = scene.MaxDeviation();
    poly.tolerance = report.delta;
    poly.comparedWith = "nef";
    poly.seconds = tessSeconds[li];
    const NodePtr polyRoot = scene.ToNode();
    const std::vector<RaySpans> polySpans = CsgrtSpans(*polyRoot, rays, windows, &poly.seconds);

    CheckRow nef = poly;
    nef.method = "nef";
    nef.comparedWith = "csgrt-analytic";
    nef.tolerance = report.delta + scene.MaxDeviation();
    auto t0 = Clock::now();
    const NefSolid solid(scene);
    std::vector<RaySpans> nefSpans(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) solid.Spans(rays[i], windows[i], nefSpans[i]);
    nef.seconds = tessSeconds[li] + Since(t0);
    nef.resultFacets = solid.ResultFacets();

    Comparer rounding{&surfaces, report.delta, report.delta};
    Comparer band{&surfaces, report.delta, nef.tolerance};
    Comparer polyBand{&surfaces, report.delta, nef.tolerance};
    Tally polyVsNef, nefVsAnalytic, polyVsAnalytic;
    for (size_t i = 0; i < rays.size(); ++i) {
      const RayComparison c = rounding(polySpans[i], nefSpans[i], rays[i], windows[i]);
      polyVsNef.Add(c);
      if (c.disagree)
        report.disagreements.push_back(
            {"csgrt-polyhedral", "nef", level, rays[i], windows[i], polySpans[i], nefSpans[i]});
      nefVsAnalytic.Add(band(nefSpans[i], analytic[i], rays[i], windows[i]));
      polyVsAnalytic.Add(polyBand(polySpans[i], analytic[i], rays[i], windows[i]));
    }
    poly.raysAlongFaces = rounding.excused;
    nef.raysAlongFaces = band.excused;
    poly.disagreeingRays = polyVsNef.disagree;
    poly.maxEndpointError = polyVsNef.maxPiece;
    poly.meanSymdiff = polyVsNef.Mean();
    poly.maxErrorVsAnalytic = polyVsAnalytic.maxPiece;
    poly.meanSymdiffVsAnalytic = polyVsAnalytic.Mean();
    nef.disagreeingRays = nefVsAnalytic.disagree;
    nef.maxEndpointError = nef.maxErrorVsAnalytic = nefVsAnalytic.maxPiece;
    nef.meanSymdiff = nef.meanSymdiffVsAnalytic = nefVsAnalytic.Mean();
    polyRows.push_back(poly);
    nefRows.push_back(nef);
    say("check: level " + std::to_string(level) + " done (" + std::to_string(poly.facets) +
        " facets, nef " + std::to_string(nef.seconds) + " s)");
  }

  // The bracket: lower(L) <= exact <= upper(L) at the finest level, csgrt-polyhedral on both.
  if (options.bracket && !scenes.empty()) {
    int level = scenes.front().level;
    for (const PolyScene& s : scenes) level = std::max(level, s.level);
    const PolyScene lower = Polyhedralize(root, level, LeafChoice::kLowerBracket, report.window);
    const PolyScene upper = Polyhedralize(root, level, LeafChoice::kUpperBracket, report.window);
    double unused = 0;
    const std::vector<RaySpans> lo = CsgrtSpans(*lower.ToNode(), rays, windows, &unused);
    const std::vector<RaySpans> hi = CsgrtSpans(*upper.ToNode(), rays, windows, &unused);
    const Surfaces loSurfaces(lower), hiSurfaces(upper);
    Comparer loCheck{&loSurfaces, report.delta, report.delta};
    Comparer hiCheck{&hiSurfaces, report.delta, report.delta};
    Tally t;
    RaySpans outside;
    for (size_t i = 0; i < rays.size(); ++i) {
      // Violations: lower − analytic and analytic − upper; must be empty up to rounding.
      SetDifference(lo[i], analytic[i], outside);
      const RayComparison a = loCheck(outside, RaySpans{}, rays[i], windows[i]);
      SetDifference(analytic[i], hi[i], outside);
      const RayComparison b = hiCheck(outside, RaySpans{}, rays[i], windows[i]);
      RayComparison both{a.symdiff + b.symdiff, std::max(a.longestPiece, b.longestPiece),
                         a.disagree || b.disagree};
      t.Add(both);
      if (both.disagree)
        report.disagreements.push_back(
            {"csgrt-analytic", "bracket", level, rays[i], windows[i], analytic[i], lo[i]});
    }
    analyticRow.comparedWith = "bracket-L" + std::to_string(level);
    analyticRow.level = -1;
    analyticRow.disagreeingRays = t.disagree;
    analyticRow.maxEndpointError = t.maxPiece;
    analyticRow.meanSymdiff = t.Mean();
    analyticRow.raysAlongFaces = loCheck.excused + hiCheck.excused;
  }

  report.rows.push_back(analyticRow);
  for (size_t i = 0; i < polyRows.size(); ++i) {
    report.rows.push_back(polyRows[i]);
    report.rows.push_back(nefRows[i]);
  }
  return report;
}

void PrintTable(const CheckReport& report, std::ostream& out) {
  char line[512];
  std::snprintf(line, sizeof line, "%-17s %5s %7s %9s %6s %8s %10s %10s %10s %6s  %s\n", "method",
                "level", "facets", "seconds", "rays", "disagree", "max_err", "mean_symd",
                "deviation", "along", "compared with");
  out << line;
  for (const CheckRow& r : report.rows) {
    const std::string level = r.level < 0 ? "-" : std::to_string(r.level);
    std::snprintf(
        line, sizeof line, "%-17s %5s %7zu %9.4f %6zu %8zu %10.3e %10.3e %10.3e %6zu  %s\n",
        r.method.c_str(), level.c_str(), r.facets, r.seconds, r.rays, r.disagreeingRays,
        r.maxEndpointError, r.meanSymdiff, r.deviation, r.raysAlongFaces, r.comparedWith.c_str());
    out << line;
  }
  out << "rounding bound delta = " << std::setprecision(3) << report.delta
      << " (world length); along: rays excused as running along a face (ill-conditioned)\n";
  for (const std::string& note : report.notes) out << "note: " << note << "\n";
}

void WriteCsv(const CheckReport& report, std::ostream& out) {
  out << "method,level,facets,seconds,rays,disagreeing_rays,max_endpoint_error,mean_symdiff,"
         "compared_with,deviation,tolerance,max_error_vs_analytic,mean_symdiff_vs_analytic,"
         "result_facets,rays_along_faces\n";
  out << std::setprecision(6);
  for (const CheckRow& r : report.rows)
    out << r.method << ',' << (r.level < 0 ? std::string() : std::to_string(r.level)) << ','
        << r.facets << ',' << r.seconds << ',' << r.rays << ',' << r.disagreeingRays << ','
        << r.maxEndpointError << ',' << r.meanSymdiff << ',' << r.comparedWith << ',' << r.deviation
        << ',' << r.tolerance << ',' << r.maxErrorVsAnalytic << ',' << r.meanSymdiffVsAnalytic
        << ',' << r.resultFacets << '\n';
}

void WriteRays(const CheckReport& report, std::ostream& out) {
  out << "# Disagreeing rays of csgrt check: replay with `csgrt spans SCENE < FILE` (each window "
         "below)\n";
  out << std::setprecision(17);
  auto spans = [&](const RaySpans& s) {
    std::ostringstream o;
    o << std::setprecision(17) << s.size();
    for (const RaySpan& x : s) o << ' ' << x.tIn << ' ' << x.tOut;
    return o.str();
  };
  for (const DisagreeingRay& d : report.disagreements) {
    out << "# " << d.method << " vs " << d.against << " level " << d.level << " window ["
        << d.window.min << ", " << d.window.max << "]\n";
    out << "#   " << d.method << ": " << spans(d.spans) << "\n";
    out << "#   " << d.against << ": " << spans(d.reference) << "\n";
    out << d.ray.o.x() << ' ' << d.ray.o.y() << ' ' << d.ray.o.z() << ' ' << d.ray.d.x() << ' '
        << d.ray.d.y() << ' ' << d.ray.d.z() << "\n";
  }
}

void DrawPlot(const std::string& csvPath, const std::string& pngPath) {
  // The temporary file first: a folder that cannot take the plot fails before Python starts.
  AtomicFile png(pngPath);
  png.ReleaseDescriptor();  // the script writes it by name
  // Debian's python3-matplotlib belongs to /usr/bin/python3, not to a python3 first on PATH.
  const char* python = "/usr/bin/python3";
  if (::access(python, X_OK) != 0) python = "python3";
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  // The script as an argument (sys.argv is then ['-c', CSV, PNG]), so that its output, errors
  // included, can be read back for the message.
  const std::string cmd = std::string(python) + " -c " + quote(kPlotScript) + " " + quote(csvPath) +
                          " " + quote(png.tempPath()) + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error(pngPath + ": cannot run " + std::string(python));
  std::string output;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) output.append(buf, n);
  const int status = pclose(p);
  if (status != 0) {
    // The last line of a Python traceback says what went wrong (ENOSPC: "[Errno 28] No space
    // left on device").
    while (!output.empty() && output.back() == '\n') output.pop_back();
    const std::string last = output.substr(output.find_last_of('\n') + 1);
    throw std::runtime_error(pngPath + ": " + python + " with matplotlib failed (status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : status) +
                             ")" + (last.empty() ? "" : ": " + last) + "; nothing was changed");
  }
  // A script that exits 0 without drawing (or a truncated file) must not replace a plot.
  char head[8] = {0};
  std::FILE* f = std::fopen(png.tempPath().c_str(), "rb");
  const size_t got = f ? std::fread(head, 1, sizeof head, f) : 0;
  if (f) std::fclose(f);
  if (got != sizeof head || std::memcmp(head, "\x89PNG\r\n\x1a\n", 8) != 0)
    throw std::runtime_error(pngPath + ": the plot script wrote no PNG; nothing was changed");
  png.Commit();
}

bool WritePlot(const std::string& csvPath, const std::string& pngPath, std::string* error) {
  try {
    DrawPlot(csvPath, pngPath);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
}

}  // namespace csgrt::reference
