#include "graspscope/render/occupancy_map.hpp"

#include <fcntl.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/render/point_cloud.hpp"

namespace graspscope::render {

namespace {

// Points file descriptor 2 at /dev/null while alive.
class QuietStderr {
 public:
  QuietStderr() : saved_(::dup(STDERR_FILENO)) {
    std::fflush(stderr);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, STDERR_FILENO);
      ::close(null);
    }
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_;
};

// A key's 16 bits per axis interleaved (x lowest): the order in which OcTree numbers its children.
std::uint64_t morton_order(const octomap::OcTreeKey& key) {
  const auto spread = [](std::uint64_t v) {
    v = (v | v << 16) & 0x0000ff0000ffULL;
    v = (v | v << 8) & 0x00f00f00f00fULL;
    v = (v | v << 4) & 0x0c30c30c30c3ULL;
    return (v | v << 2) & 0x249249249249ULL;
  };
  return spread(key[0]) | spread(key[1]) << 1 | spread(key[2]) << 2;
}

}  // namespace

struct OccupancyMap::Tree {
  explicit Tree(double resolution) : octree(resolution) {}
  octomap::OcTree octree;
};

OccupancyMap::OccupancyMap(const std::vector<Eigen::Vector3f>& points,
                           const Eigen::Vector3f& origin, double resolution, double max_range) {
  if (!(resolution > 0)) throw Error("octree resolution must be positive metres");
  // OctoMap addresses leaves with 16-bit keys centred on the origin: the tree spans
  // +-32768 leaves; points beyond it would be dropped with a warning each.
  const double reach = 32767.0 * resolution;
  double farthest = origin.cwiseAbs().maxCoeff();
  for (const auto& p : points) farthest = std::max<double>(farthest, p.cwiseAbs().maxCoeff());
  if (farthest >= reach) {
    throw Error("octree resolution " + std::to_string(resolution) + " m cannot hold points " +
                std::to_string(farthest) +
                " m from the origin (OctoMap's reach is 32767 leaves; use " +
                "a resolution above " + std::to_string(farthest / 32767.0) + " m)");
  }
  tree_ = std::make_unique<Tree>(resolution);
  octomap::OcTree& tree = tree_->octree;
  // OctoMap updates a leaf once per scan however many rays end in it or cross it, so one ray to
  // the centroid of the points in each leaf frees nearly the same space as one to every point:
  // only free leaves that no remaining ray crosses stay unknown, most of them at the edge of the
  // view (the mug's scene: 307 200 rays become 22 291; 0.7 % of the free leaves stay unknown).
  const octomap::point3d sensor(origin.x(), origin.y(), origin.z());
  octomap::Pointcloud centroids;
  for (const auto& p : voxel_grid_centroids(points, resolution))
    centroids.push_back(p.x(), p.y(), p.z());
  octomap::KeySet free, centroid_leaves;
  tree.computeUpdate(centroids, sensor, free, centroid_leaves, max_range);
  // The occupied leaves are those of the points themselves, as computeUpdate() finds them:
  // pcl::VoxelGrid's float cubes and OctoMap's double keys can disagree for points on a leaf's
  // face, and a centroid can round across one.
  octomap::KeySet occupied;
  for (const auto& p : points) {
    const octomap::point3d end(p.x(), p.y(), p.z());
    if (max_range < 0.0 || (end - sensor).norm() <= max_range)
      occupied.insert(tree.coordToKey(end));
  }
  // insertPointCloud() would update the leaves in hash order, missing the cache at every level of
  // the tree; in the tree's own order the same updates take 40 % of the time and give the same tree
  // once pruned.
  struct Update {
    std::uint64_t order;
    octomap::OcTreeKey key;
    bool occupied;
  };
  std::vector<Update> updates;
  updates.reserve(free.size() + occupied.size());
  for (const auto& key : free) {
    if (occupied.count(key) == 0) updates.push_back({morton_order(key), key, false});
  }
  for (const auto& key : occupied) updates.push_back({morton_order(key), key, true});
  std::sort(updates.begin(), updates.end(),
            [](const Update& a, const Update& b) { return a.order < b.order; });
  for (const auto& u : updates) tree.updateNode(u.key, u.occupied, /*lazy_eval=*/true);
  tree.updateInnerOccupancy();
  tree.prune();
}

OccupancyMap::OccupancyMap(const std::filesystem::path& bt_file) {
  require_readable_file(bt_file);
  tree_ = std::make_unique<Tree>(0.1);
  if (!tree_->octree.readBinary(bt_file.string()))
    throw_file_error(bt_file, "not a readable OctoMap .bt file");
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

double OccupancyMap::resolution() const { return tree_->octree.getResolution(); }
std::size_t OccupancyMap::leaf_count() const { return tree_->octree.getNumLeafNodes(); }

OccupancyMap::Cell OccupancyMap::query(const Eigen::Vector3d& p) const {
  const octomap::OcTreeNode* node = tree_->octree.search(p.x(), p.y(), p.z());
  if (node == nullptr) return Cell::kUnknown;
  return tree_->octree.isNodeOccupied(node) ? Cell::kOccupied : Cell::kFree;
}

bool OccupancyMap::occupied_in_box(
    const Eigen::Isometry3d& box_pose, const Eigen::Vector3d& half_extents,
    const std::function<bool(const Eigen::Vector3d&)>& in_view) const {
  // The box's axis-aligned bounds in the map frame limit the leaves visited.
  Eigen::AlignedBox3d bounds;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d local((corner & 1) ? half_extents.x() : -half_extents.x(),
                                (corner & 2) ? half_extents.y() : -half_extents.y(),
                                (corner & 4) ? half_extents.z() : -half_extents.z());
    bounds.extend(box_pose * local);
  }
  const Eigen::Isometry3d to_box = box_pose.inverse();
  octomap::OcTree& tree = tree_->octree;
  const octomap::point3d lo(bounds.min().x(), bounds.min().y(), bounds.min().z());
  const octomap::point3d hi(bounds.max().x(), bounds.max().y(), bounds.max().z());
  auto inside = [&](const octomap::point3d& c) {
    const Eigen::Vector3d local = to_box * Eigen::Vector3d(c.x(), c.y(), c.z());
    return (local.cwiseAbs().array() <= half_extents.array()).all();
  };
  if (in_view) {
    // Every leaf of the bounds, by key: the tree stores no node for unknown space.
    octomap::OcTreeKey k_lo, k_hi;
    if (!tree.coordToKeyChecked(lo, k_lo) || !tree.coordToKeyChecked(hi, k_hi)) return true;
    for (unsigned x = k_lo[0]; x <= k_hi[0]; ++x)
      for (unsigned y = k_lo[1]; y <= k_hi[1]; ++y)
        for (unsigned z = k_lo[2]; z <= k_hi[2]; ++z) {
          const octomap::OcTreeKey key(x, y, z);
          const octomap::point3d c = tree.keyToCoord(key);
          if (!inside(c)) continue;
          const octomap::OcTreeNode* node = tree.search(key);
          if (node != nullptr ? tree.isNodeOccupied(node)
                              : in_view(Eigen::Vector3d(c.x(), c.y(), c.z())))
            return true;
        }
    return false;
  }
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (tree.isNodeOccupied(*it) && inside(it.getCoordinate())) return true;
  }
  return false;
}

void OccupancyMap::write_bt(const std::filesystem::path& path) const {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    // Debian's liboctomap reports " done." on stderr (fprintf) after writing; keep it quiet.
    const QuietStderr quiet;
    std::ofstream out(tmp, std::ios::binary);
    if (!out || !tree_->octree.writeBinaryConst(out))
      throw_file_error(path, "cannot write OctoMap");
    out.close();
    if (!out) throw_file_error(path, "cannot write OctoMap (disk full?)");
  });
}

}  // namespace graspscope::render
