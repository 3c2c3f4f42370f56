// `csgrt check`: csgrt's spans against the Nef reference, and what each answer costs.
//
// Methods (one CSV row each, per tessellation level where it has one):
//   csgrt-polyhedral  csgrt's span algebra over the very leaves Nef gets (Mesh primitives);
//                     compared with nef at the same level: must agree to rounding on every ray.
//   nef               the exact Nef booleans over those leaves; compared with csgrt-analytic.
//   csgrt-analytic    csgrt over the exact primitives; compared with the bracket
//                     lower(L) <= exact <= upper(L) at the finest level (csgrt-polyhedral over
//                     inner/outer tessellations, swapped for subtrahends): tolerance-free up to
//                     rounding, since the operators are monotone.
//
// Disagreement. Rounding moves a surface by at most delta (a world length), so an end of a span
// moves by delta / (|d| cos), cos between the ray and the surface there. A ray disagrees when a
// piece of the symmetric difference of two answers is longer than the tolerance at its two ends
// AND its midpoint is farther than delta from every leaf surface (a ray running along a face is
// ill-conditioned: a perturbation of delta turns its answer from empty to full). For nef against
// csgrt-analytic, delta also includes the tessellation's deviation h (the exclusion band of
// robustness.md B.5), so a disagreement there means a wrong answer, not a coarse mesh. Excused
// pieces (along a face) are counted per row and left out of the error columns, which would
// otherwise measure the conditioning of those rays rather than the method.
//
// The rounding bound: delta = 64 eps kappa L, where L = |window centre| + 3 * window radius
// bounds every coordinate and distance met along the compared rays (origins sit 2 radii out),
// kappa is the largest condition number ||M|| ||M^-1|| of the leaves' transforms (csgrt carries
// the ray through the double inverse; Nef applies M exactly), and 64 covers the ~20 rounded
// operations of transform, watertight ray/triangle test and t division with room to spare.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "csg/reference/reference.h"

namespace csgrt::reference {

struct CheckOptions {
  size_t rays = 1000;
  uint64_t seed = 1;
  std::vector<int> levels = {0, 1, 2, 3};
  bool bracket = true;  // run the bracket check of csgrt-analytic (finest level)
  // When the levels are the defaults (not asked for), a level whose leaves have more triangles
  // than this is skipped, and the report says so. Measured on cube_minus_spheres.json (a cube
  // minus 300 spheres, 200 rays, a loaded 2-core machine): level 2, 96 012 leaf triangles, took
  // 133 s and 1.2 GB for nef; level 3 has four times the triangles.
  bool levelsGiven = false;
  size_t defaultLevelFacetBudget = 100000;
};

struct CheckRow {
  std::string method;  // csgrt-polyhedral, csgrt-analytic, nef
  int level = -1;      // -1: not tessellated
  size_t facets = 0;   // triangles of the polyhedral leaves
  double seconds = 0;  // all the work of the method for these rays (see RunCheck)
  size_t rays = 0;
  size_t disagreeingRays = 0;
  double maxEndpointError = 0;  // longest piece of the symmetric difference, world length
  double meanSymdiff = 0;       // mean length of the symmetric difference per ray
  std::string comparedWith;     // what the three columns above compare against
  double deviation = 0;         // largest leaf deviation h at this level (world)
  double tolerance = 0;         // delta used for disagreement
  // Against csgrt-analytic (all methods), for the error-vs-time plot.
  double maxErrorVsAnalytic = 0, meanSymdiffVsAnalytic = 0;
  size_t resultFacets = 0;  // nef: facets (polygons) of the result
  // Rays with a piece excused as running along a face (left out of the error columns).
  size_t raysAlongFaces = 0;
};

struct DisagreeingRay {
  std::string method, against;
  int level = -1;
  Ray ray;
  TRange window;
  RaySpans spans, reference;
};

struct CheckReport {
  std::vector<CheckRow> rows;
  std::vector<DisagreeingRay> disagreements;
  Bounds3 window;                  // the compared world box; every ray is clipped to it
  double delta = 0;                // the rounding bound
  std::vector<std::string> notes;  // printed under the table (e.g. levels skipped)
  bool PolyhedralAgrees() const;   // csgrt-polyhedral agrees with nef on every ray
};

// Runs every method on the same rays. Timing (seconds): csgrt-analytic = compiling the tree +
// the span queries; csgrt-polyhedral = tessellating + building the Mesh BVHs + compiling + the
// queries; nef = tessellating + building the leaf Nef polyhedra + the booleans and
// regularizations + collecting the result's facets into a bounding volume hierarchy + the ray
// casts.
// progress (may be null) gets a line per finished step.
CheckReport RunCheck(const Node& root, const CheckOptions& options, std::ostream* progress);

// The rays: half uniformly random through the window, half aimed at the polyhedral leaves'
// vertices and edges, grazing their silhouettes, lying in their face planes, and running along
// the coordinate axes exactly through vertices.
std::vector<Ray> MakeCheckRays(const std::vector<const PolyScene*>& scenes, const Bounds3& window,
                               size_t count, uint64_t seed);

void PrintTable(const CheckReport& report, std::ostream& out);
void WriteCsv(const CheckReport& report, std::ostream& out);
// One ray per line, `ox oy oz dx dy dz` (17 digits, replayable with `csgrt spans`), each after
// comment lines with its window and both answers.
void WriteRays(const CheckReport& report, std::ostream& out);
// Error against run time, log-log, from the CSV (runs examples/plot_check.py, embedded, with
// /usr/bin/python3 and matplotlib), written as every csgrt output is (csg/base/output_file.h):
// the script draws into a temporary file beside pngPath, which replaces pngPath only once the
// script succeeded and the file is a PNG. Throws OutputError when the file system fails, or
// std::runtime_error naming what failed (no Python, no matplotlib, the script's last message);
// pngPath is then unchanged and no temporary file is left.
void DrawPlot(const std::string& csvPath, const std::string& pngPath);
// DrawPlot for a caller that goes on without the plot: false and DrawPlot's message in *error.
bool WritePlot(const std::string& csvPath, const std::string& pngPath, std::string* error);

}  // namespace csgrt::reference
