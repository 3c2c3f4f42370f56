#include "render/readers/openscad_facets.h"

#include <cmath>
#include <vector>

namespace csgrt {

namespace {

// OpenSCAD's GRID_FINE: radii below it give a triangle.
constexpr double kGridFine = 0.00000095367431640625;

// Reduces an angle to [0, 360) the way OpenSCAD's sin_degrees/cos_degrees do.
double Wrap360(double x) {
  if (x < 360.0 && x >= 0.0) return x;
  if (x < 360.0 && x >= -360.0) return x + 360.0;
  x = std::fmod(x, 360.0);
  return x < 0.0 ? x + 360.0 : x;
}

struct Circle {
  std::vector<double> x, y;
};

Circle MakeCircle(double r, int n) {
  Circle c;
  c.x.resize(n);
  c.y.resize(n);
  for (int i = 0; i < n; ++i) {
    const double phi = (360.0 * i) / n;
    c.x[i] = r * OpenScadCosDegrees(phi);
    c.y[i] = r * OpenScadSinDegrees(phi);
  }
  return c;
}

// Appends a ring at height z and returns the index of its first vertex.
uint32_t AddRing(PolyMesh& m, const Circle& c, double z) {
  const uint32_t first = static_cast<uint32_t>(m.vertices.size());
  for (size_t i = 0; i < c.x.size(); ++i) m.vertices.emplace_back(c.x[i], c.y[i], z);
  return first;
}

// Joins ring a (below) to ring b (above), both of n vertices counter-clockwise seen from +z:
// outward faces run a[i] -> a[i+1] -> b[i+1] -> b[i].
void AddBand(PolyMesh& m, uint32_t a, uint32_t b, int n) {
  for (int i = 0; i < n; ++i) {
    const uint32_t j = static_cast<uint32_t>((i + 1) % n);
    const uint32_t ui = static_cast<uint32_t>(i);
    m.triangles.push_back({a + ui, a + j, b + j});
    m.triangles.push_back({a + ui, b + j, b + ui});
  }
}

// A ring to a single apex above (up) or below it.
void AddFan(PolyMesh& m, uint32_t ring, uint32_t apex, int n, bool apexAbove) {
  for (int i = 0; i < n; ++i) {
    const uint32_t ui = ring + static_cast<uint32_t>(i);
    const uint32_t j = ring + static_cast<uint32_t>((i + 1) % n);
    if (apexAbove)
      m.triangles.push_back({ui, j, apex});
    else
      m.triangles.push_back({j, ui, apex});
  }
}

// A flat cap over a ring: facing +z (top) or -z (bottom). A fan from vertex 0 of the convex
// polygon.
void AddCap(PolyMesh& m, uint32_t ring, int n, bool top) {
  for (int i = 1; i + 1 < n; ++i) {
    const uint32_t b = ring + static_cast<uint32_t>(i);
    const uint32_t c = ring + static_cast<uint32_t>(i + 1);
    if (top)
      m.triangles.push_back({ring, b, c});
    else
      m.triangles.push_back({ring, c, b});
  }
}

}  // namespace

double OpenScadSinDegrees(double x) {
  x = Wrap360(x);
  const bool oppose = x >= 180.0;
  if (oppose) x -= 180.0;
  if (x > 90.0) x = 180.0 - x;
  double res;
  if (x < 45.0) {
    res = x == 30.0 ? 0.5 : std::sin(x * kPi / 180.0);
  } else if (x == 45.0) {
    res = std::sqrt(0.5);
  } else {
    res = x == 90.0 ? 1.0 : std::cos((90.0 - x) * kPi / 180.0);
  }
  return oppose ? -res : res;
}

double OpenScadCosDegrees(double x) {
  x = Wrap360(x);
  bool oppose = x >= 180.0;
  if (oppose) x -= 180.0;
  if (x > 90.0) {
    x = 180.0 - x;
    oppose = !oppose;
  }
  double res;
  if (x > 45.0) {
    res = x == 60.0 ? 0.5 : (x == 90.0 ? 0.0 : std::sin((90.0 - x) * kPi / 180.0));
  } else if (x == 45.0) {
    res = std::sqrt(0.5);
  } else {
    res = x == 0.0 ? 1.0 : std::cos(x * kPi / 180.0);
  }
  return oppose ? -res : res;
}

int OpenScadFragments(double r, const OpenScadResolution& res) {
  if (r < kGridFine || std::isinf(res.fn) || std::isnan(res.fn)) return 3;
  // Clamped far above any real model (a sphere has about n * n / 2 vertices) so the conversion
  // to int stays defined for $fn = 1e300 or $fa = $fs = 0; the reader's mesh size limit then
  // rejects such counts with a message.
  constexpr double kMaxFragments = 1 << 24;
  if (res.fn > 0.0) return static_cast<int>(std::fmin(res.fn >= 3 ? res.fn : 3, kMaxFragments));
  return static_cast<int>(std::fmin(
      std::ceil(std::fmax(std::fmin(360.0 / res.fa, r * 2 * kPi / res.fs), 5)), kMaxFragments));
}

PolyMesh OpenScadSphereMesh(double r, const OpenScadResolution& res) {
  const int n = OpenScadFragments(r, res);
  const int rings = (n + 1) / 2;
  PolyMesh m;
  std::vector<uint32_t> ringStart(rings);
  // Ring 0 is the top one (polar angle near 0, z near +r).
  for (int i = 0; i < rings; ++i) {
    const double phi = (180.0 * (i + 0.5)) / rings;
    ringStart[i] =
        AddRing(m, MakeCircle(r * OpenScadSinDegrees(phi), n), r * OpenScadCosDegrees(phi));
  }
  for (int i = 0; i + 1 < rings; ++i) AddBand(m, ringStart[i + 1], ringStart[i], n);
  AddCap(m, ringStart[0], n, /*top=*/true);
  AddCap(m, ringStart[rings - 1], n, /*top=*/false);
  return m;
}

PolyMesh OpenScadCylinderMesh(double h, double r1, double r2, bool center,
                              const OpenScadResolution& res) {
  const int n = OpenScadFragments(std::fmax(r1, r2), res);
  const double z1 = center ? -h / 2 : 0;
  const double z2 = center ? h / 2 : h;
  PolyMesh m;
  if (r1 > 0 && r2 > 0) {
    const uint32_t bottom = AddRing(m, MakeCircle(r1, n), z1);
    const uint32_t top = AddRing(m, MakeCircle(r2, n), z2);
    AddBand(m, bottom, top, n);
    AddCap(m, bottom, n, /*top=*/false);
    AddCap(m, top, n, /*top=*/true);
  } else if (r1 > 0) {
    const uint32_t bottom = AddRing(m, MakeCircle(r1, n), z1);
    m.vertices.emplace_back(0, 0, z2);
    AddFan(m, bottom, static_cast<uint32_t>(m.vertices.size() - 1), n, /*apexAbove=*/true);
    AddCap(m, bottom, n, /*top=*/false);
  } else {
    const uint32_t top = AddRing(m, MakeCircle(r2, n), z2);
    m.vertices.emplace_back(0, 0, z1);
    AddFan(m, top, static_cast<uint32_t>(m.vertices.size() - 1), n, /*apexAbove=*/false);
    AddCap(m, top, n, /*top=*/true);
  }
  return m;
}

}  // namespace csgrt
