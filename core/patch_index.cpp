#include "core/patch_index.hpp"

#include <nanoflann.hpp>

namespace sightline {
namespace {

struct CentreCloud {
  const std::vector<Patch>* patches;
  std::size_t kdtree_get_point_count() const { return patches->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*patches)[i].centre[dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CentreCloud>,
                                                 CentreCloud, 3, std::uint32_t>;

// Collects indices only; nanoflann's default result set also stores distances we do not need.
struct IdCollector {
  double radius_sq;
  std::vector<std::uint32_t>& out;
  bool full() const { return true; }
  double worstDist() const { return radius_sq; }
  bool addPoint(double dist_sq, std::uint32_t index) {
    if (dist_sq <= radius_sq) out.push_back(index);
    return true;
  }
};

}  // namespace

struct PatchIndex::Impl {
  CentreCloud cloud;
  Tree tree;
  explicit Impl(const PatchSet& set)
      : cloud{&set.patches}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

PatchIndex::PatchIndex(const PatchSet& patches) : impl_(std::make_unique<Impl>(patches)) {}
PatchIndex::~PatchIndex() = default;

void PatchIndex::within(const Vec3& p, double radius, std::vector<std::uint32_t>& out) const {
  out.clear();
  IdCollector collect{radius * radius, out};
  const double q[3] = {p.x(), p.y(), p.z()};
  impl_->tree.findNeighbors(collect, q, nanoflann::SearchParams());
}

}  // namespace sightline
