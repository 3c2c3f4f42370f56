#include "csg/tree.h"

#include <sstream>

#include "csg/tree_compile.h"

namespace csgrt {

std::vector<const SpanList*>& EvalScratch::ListPtrs(size_t depth) {
  while (ptrs_.size() <= depth) ptrs_.emplace_back();
  return ptrs_[depth];
}

std::vector<uint32_t>& EvalScratch::Candidates(size_t depth) {
  while (candidates_.size() <= depth) candidates_.emplace_back();
  return candidates_[depth];
}

CsgTree::CsgTree(const Node& root, const Options& options) : options_(options) {
  TreeCompiler(*this).Compile(root);
}

Vec3 CsgTree::WorldNormal(const Ray& r, const Boundary& b) const {
  const CompiledLeaf& l = leaves_[b.leaf];
  Vec3 n;
  if (l.identity) {
    n = l.primitive->Normal(r.At(b.t), b.face);
  } else {
    // The hit point in object space from the object-space ray (same t), then the normal back by
    // the inverse transpose.
    const Vec3 pObj = l.objectFromWorld.Apply(r).At(b.t);
    n = l.worldFromObject.Normal(l.primitive->Normal(pObj, b.face));
  }
  const double len = n.norm();
  if (len > 0 && std::isfinite(len)) n /= len;
  return b.flipped ? -n : n;
}

std::string CsgTree::ToString() const {
  std::ostringstream o;
  o << "CsgTree{" << nodes_.size() << " nodes, " << leaves_.size() << " leaves, depth " << depth_
    << ", bounds " << bounds_.ToString() << "}";
  return o.str();
}

}  // namespace csgrt
