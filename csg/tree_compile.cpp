#include "csg/tree_compile.h"

#include <algorithm>
#include <string>
#include <utility>

#include "csg/base/input_error.h"

namespace csgrt {

void TreeCompiler::Compile(const Node& root) {
  CsgTree& t = tree_;
  t.root_ = CompileOperand(Operand{&root, root.transform, root.material, kNoMaterial});
  t.bounds_ = t.root_ >= 0 ? t.nodes_[t.root_].bounds : Bounds3();
  for (uint32_t s : t.surfaces_) t.bounds_.Extend(t.leaves_[s].worldBounds);
  t.boundsScale_ = t.bounds_.IsFinite() ? t.bounds_.Scale() : 0.0;
  t.stats_.leaves = t.leaves_.size() - t.surfaces_.size();
  t.stats_.surfaces = t.surfaces_.size();
  BuildSurfaceBvh();
}

void TreeCompiler::BuildSurfaceBvh() {
  std::vector<Bounds3> boxes;
  boxes.reserve(tree_.surfaces_.size());
  for (uint32_t s : tree_.surfaces_) boxes.push_back(tree_.leaves_[s].worldBounds);
  tree_.surfaceBvh_ = Bvh(boxes);
}

TreeCompiler::Operand TreeCompiler::ChildOperand(const Operand& parent, const Node& c) const {
  return Operand{&c, parent.worldFromNode * c.transform,
                 c.material != kNoMaterial ? c.material : parent.material, parent.forcedMaterial};
}

bool TreeCompiler::Spliceable(const Node& c, NodeKind kind) const {
  return tree_.options_.flatten && c.kind == kind && !c.children.empty() &&
         !c.cutsTakeMinuendMaterial;
}

void TreeCompiler::Gather(const Operand& parent, NodeKind kind, size_t from,
                          std::vector<Operand>& out) {
  std::vector<Operand> stack;
  for (size_t i = parent.node->children.size(); i-- > from;)
    stack.push_back(ChildOperand(parent, *parent.node->children[i]));
  while (!stack.empty()) {
    Operand c = stack.back();
    stack.pop_back();
    if (Spliceable(*c.node, kind)) {
      ++tree_.stats_.flattened;
      ++tree_.stats_.inputNodes;
      for (size_t i = c.node->children.size(); i-- > 0;)
        stack.push_back(ChildOperand(c, *c.node->children[i]));
    } else {
      out.push_back(c);
    }
  }
}

void TreeCompiler::GatherDifference(const Operand& o, std::vector<Operand>& out) {
  // Walk down the minuend chain, collecting each level's subtrahends (innermost level first,
  // which keeps the children in the order they were written).
  std::vector<Operand> chain{o};
  while (true) {
    const Operand& top = chain.back();
    const Node& m = *top.node->children[0];
    if (!Spliceable(m, NodeKind::kDifference) || top.node->cutsTakeMinuendMaterial) break;
    ++tree_.stats_.flattened;
    ++tree_.stats_.inputNodes;
    chain.push_back(ChildOperand(top, m));
  }
  const Operand& innermost = chain.back();
  out.push_back(ChildOperand(innermost, *innermost.node->children[0]));
  for (size_t k = chain.size(); k-- > 0;) {
    Operand level = chain[k];
    if (level.node->cutsTakeMinuendMaterial) {
      const Node& m = *level.node->children[0];
      level.forcedMaterial = m.material != kNoMaterial ? m.material : level.material;
    }
    Gather(level, NodeKind::kUnion, 1, out);
  }
}

int32_t TreeCompiler::AddLeaf(const Operand& o, bool solidParent) {
  CsgTree& t = tree_;
  const Node& n = *o.node;
  const Primitive& p = *n.primitive;
  CompiledLeaf leaf;
  leaf.primitive = n.primitive;
  leaf.worldFromObject = o.worldFromNode;
  leaf.objectFromWorld = o.worldFromNode.Inverse();
  leaf.identity = o.worldFromNode.IsIdentity();
  if (!leaf.identity) {
    // The ray's product rounds each component within gamma(3) of |M| |o| + |c|; the matrix
    // itself, a product of a few rounded factors, is taken to be within gamma(16) of the exact
    // transform, and an inverse that is not the exact one adds its measured residual: the
    // linear part's relative to |M|, the translation's as a length.
    const Mat4 res = leaf.objectFromWorld.Matrix() * o.worldFromNode.Matrix() - Mat4::Identity();
    leaf.rayGamma = Gamma(19) + res.topLeftCorner<3, 3>().cwiseAbs().maxCoeff();
    leaf.rayAbs = res.topRightCorner<3, 1>().cwiseAbs().maxCoeff();
  }
  leaf.material = o.forcedMaterial != kNoMaterial ? o.forcedMaterial : o.material;
  leaf.worldBounds = o.worldFromNode.Apply(p.Bounds());
  leaf.origin = n.origin;
  t.leaves_.push_back(std::move(leaf));
  const uint32_t id = static_cast<uint32_t>(t.leaves_.size() - 1);
  if (!p.IsSolid()) {
    if (solidParent)
      throw CompileError(n.origin, "a " + std::string(p.Name()) +
                                       " is a surface, not a solid: it cannot be an operand of "
                                       "an intersection or a difference");
    t.surfaces_.push_back(id);
    return -1;
  }
  CsgTree::OpNode op;
  op.kind = NodeKind::kPrimitive;
  op.leaf = id;
  op.bounds = t.leaves_[id].worldBounds;
  t.nodes_.push_back(std::move(op));
  return static_cast<int32_t>(t.nodes_.size() - 1);
}

int32_t TreeCompiler::AddOperator(NodeKind kind, std::vector<int32_t> children) {
  CsgTree& t = tree_;
  CsgTree::OpNode op;
  op.kind = kind;
  op.children = std::move(children);
  switch (kind) {
    case NodeKind::kUnion:
    case NodeKind::kGroup:
      for (int32_t c : op.children) op.bounds.Extend(t.nodes_[c].bounds);
      break;
    case NodeKind::kIntersection:
      op.bounds = Bounds3::Infinite();
      for (int32_t c : op.children) op.bounds = Intersect(op.bounds, t.nodes_[c].bounds);
      break;
    case NodeKind::kDifference:
      op.bounds = t.nodes_[op.children[0]].bounds;
      break;
    case NodeKind::kPrimitive:
      break;
  }
  // A BVH over the children a ray may skip: a union's or a group's, or a difference's
  // subtrahends.
  const size_t first = kind == NodeKind::kDifference ? 1 : 0;
  if (kind != NodeKind::kIntersection && op.children.size() - first >= t.options_.bvhMinChildren) {
    std::vector<Bounds3> b;
    for (size_t i = first; i < op.children.size(); ++i)
      b.push_back(t.nodes_[op.children[i]].bounds);
    op.bvh = std::make_unique<Bvh>(b);
    ++t.stats_.bvhNodes;
  }
  for (int32_t c : op.children) op.height = std::max(op.height, t.nodes_[c].height + 1);
  ++t.stats_.operators;
  t.nodes_.push_back(std::move(op));
  return static_cast<int32_t>(t.nodes_.size() - 1);
}

bool TreeCompiler::Start(const Operand& o, bool solidParent, bool groupParent, size_t depth) {
  const Node& n = *o.node;
  ++tree_.stats_.inputNodes;
  tree_.depth_ = std::max(tree_.depth_, depth);
  if (n.kind == NodeKind::kPrimitive) {
    result_ = AddLeaf(o, solidParent);
    return true;
  }
  if (n.children.empty()) {  // an empty operator is the empty set
    result_ = -1;
    return true;
  }
  // Under an operator a group is only its membership: the union of its children.
  const NodeKind kind = n.kind == NodeKind::kGroup && !groupParent ? NodeKind::kUnion : n.kind;
  Frame f{kind, depth, {}, 0, {}, {}, 0};
  if (kind == NodeKind::kDifference)
    GatherDifference(o, f.operands);
  else
    Gather(o, kind, 0, f.operands);
  f.kids.reserve(f.operands.size());
  frames_.push_back(std::move(f));
  return false;
}

bool TreeCompiler::Accept(Frame& f) {
  const int32_t c = result_;
  const size_t i = f.next - 1;
  if (c < 0) {
    // An empty operand: it vanishes from a union and from a difference's subtrahends, empties
    // an intersection, and empties a difference when it is the minuend.
    if (f.kind == NodeKind::kIntersection || (f.kind == NodeKind::kDifference && i == 0)) {
      ++tree_.stats_.foldedEmpty;
      return false;
    }
  } else if (tree_.options_.prune && f.kind == NodeKind::kDifference && i > 0 &&
             !tree_.nodes_[f.kids[0]].bounds.Overlaps(tree_.nodes_[c].bounds)) {
    ++tree_.stats_.droppedSubtrahends;
  } else {
    f.kids.push_back(c);
    if (f.kind == NodeKind::kGroup)
      f.kidLeaves.emplace_back(f.operandLeaves, static_cast<uint32_t>(tree_.leaves_.size()));
  }
  return true;
}

int32_t TreeCompiler::Finish(NodeKind kind, std::vector<int32_t> kids,
                             std::vector<std::pair<uint32_t, uint32_t>> kidLeaves) {
  if (kids.empty()) return -1;
  if (kids.size() == 1) return kids[0];  // a one-child operator is its child
  const int32_t node = AddOperator(kind, std::move(kids));
  if (kind == NodeKind::kGroup) {
    tree_.nodes_[node].childLeaves = std::move(kidLeaves);
    ++tree_.stats_.groups;
  }
  if (tree_.options_.prune && kind == NodeKind::kIntersection &&
      tree_.nodes_[node].bounds.Empty()) {
    ++tree_.stats_.foldedEmpty;
    return -1;
  }
  return node;
}

int32_t TreeCompiler::CompileOperand(const Operand& root) {
  if (Start(root, false, true, 1)) return result_;
  bool returned = false;  // result_ holds the operand frames_.back() is waiting for
  while (!frames_.empty()) {
    Frame& f = frames_.back();
    if (returned) {
      returned = false;
      if (!Accept(f)) {
        frames_.pop_back();
        result_ = -1;
        returned = true;
        continue;
      }
    }
    if (f.next < f.operands.size()) {
      const Operand o = f.operands[f.next++];
      const bool solidOp = f.kind == NodeKind::kIntersection || f.kind == NodeKind::kDifference;
      const bool groupOp = f.kind == NodeKind::kGroup;
      f.operandLeaves = static_cast<uint32_t>(tree_.leaves_.size());
      // May push a frame (f is not used after this).
      returned = Start(o, solidOp, groupOp, f.depth + 1);
      continue;
    }
    // Every operand compiled: the node itself.
    const NodeKind kind = f.kind;
    std::vector<int32_t> kids = std::move(f.kids);
    std::vector<std::pair<uint32_t, uint32_t>> kidLeaves = std::move(f.kidLeaves);
    frames_.pop_back();
    result_ = Finish(kind, std::move(kids), std::move(kidLeaves));
    returned = true;
  }
  return result_;
}

}  // namespace csgrt
