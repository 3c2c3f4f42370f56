#include "csg/reference/convex_decomposition.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/convex_decomposition_3.h>

#include <array>

namespace csgrt {

bool ConvexDecompositionAvailable() { return true; }

std::vector<std::vector<Vec3>> ConvexParts(const PolyMesh& closedMesh) {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  using Polyhedron = CGAL::Polyhedron_3<K>;
  using Nef = CGAL::Nef_polyhedron_3<K>;
  namespace PMP = CGAL::Polygon_mesh_processing;

  std::vector<K::Point_3> points;
  for (const Vec3& v : closedMesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<size_t, 3>> faces;
  for (const auto& t : closedMesh.triangles) faces.push_back({t[0], t[1], t[2]});
  PMP::repair_polygon_soup(points, faces);
  // A mesh pinched at a vertex or an edge (two parts touching) has to have points duplicated to
  // become a polyhedron, and a Nef polyhedron of that self-touching surface is ill-formed (CGAL
  // crashes building it; openscad refuses such a mesh too).
  if (!PMP::orient_polygon_soup(points, faces))
    throw std::runtime_error("the mesh is not a manifold (it pinches at a vertex or an edge)");
  Polyhedron poly;
  PMP::polygon_soup_to_polygon_mesh(points, faces, poly);
  if (poly.empty()) return {};
  if (!poly.is_closed()) throw std::runtime_error("the mesh is not closed");
  // Parts touching along an edge or a face make a combinatorially closed surface that meets
  // itself, which the Nef construction does not survive either.
  if (PMP::does_self_intersect(poly))
    throw std::runtime_error("the mesh is not a manifold (it meets itself)");
  PMP::orient_to_bound_a_volume(poly);

  Nef nef(poly);
  CGAL::convex_decomposition_3(nef);
  std::vector<std::vector<Vec3>> parts;
  // The first volume is the unbounded outside; every marked volume after it is a convex part.
  auto ci = nef.volumes_begin();
  for (++ci; ci != nef.volumes_end(); ++ci) {
    if (!ci->mark()) continue;
    Polyhedron part;
    nef.convert_inner_shell_to_polyhedron(ci->shells_begin(), part);
    std::vector<Vec3> pts;
    pts.reserve(part.size_of_vertices());
    for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v)
      pts.emplace_back(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()),
                       CGAL::to_double(v->point().z()));
    parts.push_back(std::move(pts));
  }
  return parts;
}

}  // namespace csgrt
