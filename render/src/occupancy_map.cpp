#include "graspscope/render/occupancy_map.hpp"

#include <fcntl.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <span>
#include <unordered_map>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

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

// A set of keys as bits in tiles of 16^3 keys, allocated where a key falls, listed in Morton
// order: a key's Morton code is its tile's code followed by its 12 bits within the tile. Ray
// after ray stays in one tile for several leaves, so the last tile found is kept.
class KeyBits {
 public:
  void set(const octomap::OcTreeKey& key) {
    const auto [word, bit] = locate(key);
    tile_bits_[word] |= std::uint64_t{1} << bit;
  }
  void clear(const octomap::OcTreeKey& key) {
    const auto [word, bit] = locate(key);
    tile_bits_[word] &= ~(std::uint64_t{1} << bit);
  }
  std::vector<std::uint64_t> morton_codes() const {
    std::vector<std::uint64_t> codes;
    std::vector<std::pair<std::uint64_t, std::size_t>> tiles(tiles_.begin(), tiles_.end());
    std::sort(tiles.begin(), tiles.end());
    for (const auto& [code, first] : tiles) {
      const std::uint64_t base = code << (3 * kTileBits);
      for (std::size_t w = 0; w < kTileWords; ++w)
        for (std::uint64_t word = tile_bits_[first + w]; word != 0; word &= word - 1)
          codes.push_back(base | (64 * w + static_cast<unsigned>(std::countr_zero(word))));
    }
    return codes;
  }

 private:
  static constexpr unsigned kTileBits = 4;  // 16 keys a side, 4096 bits a tile
  static constexpr std::size_t kTileWords = (std::size_t{1} << (3 * kTileBits)) / 64;

  std::pair<std::size_t, unsigned> locate(const octomap::OcTreeKey& key) {
    const std::uint64_t code = morton_order(key);
    const std::uint64_t tile = code >> (3 * kTileBits);
    if (tile != last_tile_ || tile_bits_.empty()) {
      const auto [it, added] = tiles_.try_emplace(tile, tile_bits_.size());
      if (added) tile_bits_.resize(tile_bits_.size() + kTileWords, 0);
      last_tile_ = tile;
      last_first_ = it->second;
    }
    const auto in_tile = static_cast<unsigned>(code & ((std::uint64_t{1} << (3 * kTileBits)) - 1));
    return {last_first_ + in_tile / 64, in_tile % 64};
  }

  std::unordered_map<std::uint64_t, std::size_t> tiles_;  // tile code -> its first word
  std::vector<std::uint64_t> tile_bits_;
  std::uint64_t last_tile_ = 0;
  std::size_t last_first_ = 0;
};

// An OcTree built from the top down: a node for each cube of leaves that are not all alike
// (free, occupied or unknown), a leaf for each cube whose leaves all are: the pruned tree,
// without making the finest leaves that pruning would merge (the mug's scene: 110 000 nodes, not
// 1.2 million).
class BuiltTree : public octomap::OcTree {
 public:
  using OcTree::OcTree;

  // known: the known leaves' Morton codes, ascending, each shifted left by one with the low bit
  // set for an occupied leaf.
  void build(std::span<const std::uint64_t> known) {
    if (known.empty()) return;
    if (root == nullptr) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      size_changed = true;
    }
    build(root, tree_depth, known);
    updateInnerOccupancy();
  }

 private:
  void build(octomap::OcTreeNode* node, unsigned level, std::span<const std::uint64_t> known) {
    // The node's cube holds 8^level finest leaves.
    const bool occupied = known.front() & 1;
    if (level == 0 || (known.size() == std::uint64_t{1} << (3 * level) &&
                       std::all_of(known.begin(), known.end(),
                                   [&](std::uint64_t k) { return (k & 1) == occupied; }))) {
      node->setLogOdds(occupied ? getProbHitLog() : getProbMissLog());
      return;
    }
    const unsigned shift = 3 * (level - 1) + 1;
    auto first = known.begin();
    for (unsigned child = 0; child < 8 && first != known.end(); ++child) {
      const auto last = std::partition_point(
          first, known.end(), [&](std::uint64_t k) { return ((k >> shift) & 7) <= child; });
      if (last != first)
        build(createNodeChild(node, child), level - 1,
              {first, static_cast<std::size_t>(last - first)});
      first = last;
    }
  }
};

}  // namespace

struct OccupancyMap::Tree {
  explicit Tree(double resolution) : octree(resolution) {}
  BuiltTree octree;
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
  BuiltTree& tree = tree_->octree;
  const octomap::point3d sensor(origin.x(), origin.y(), origin.z());
  // Each leaf that holds points is updated once, as OctoMap updates it once per scan however
  // many rays end in it, and gets one ray, to the centroid of its points: a full insertion's
  // occupied leaves exactly, nearly its free ones (only free leaves that no remaining ray
  // crosses stay unknown, most of them at the edge of the view: the mug's scene's 307 200 rays
  // become about 22 000). Points beyond max_range free space up to it and occupy nothing,
  // grouped by their leaf the same way. The leaves are then taken in the tree's (Morton) order.
  struct Leaf {
    std::uint64_t order;  // beyond max_range in the top bit, then the key's Morton code
    octomap::OcTreeKey key;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t count = 0;
    octomap::point3d ray_end;
    bool occupied() const { return (order >> 63) == 0; }
  };
  std::vector<Leaf> leaves;
  std::unordered_map<std::uint64_t, std::size_t> leaf_of;  // order -> index into leaves
  for (const Eigen::Vector3f& p : points) {
    const octomap::point3d end(p.x(), p.y(), p.z());
    const bool beyond = max_range >= 0.0 && (end - sensor).norm() > max_range;
    const octomap::OcTreeKey key = tree.coordToKey(end);
    const std::uint64_t order = morton_order(key) | std::uint64_t{beyond} << 63;
    const auto [it, added] = leaf_of.try_emplace(order, leaves.size());
    if (added) leaves.push_back({order, key, Eigen::Vector3d::Zero(), 0, {}});
    Leaf& leaf = leaves[it->second];
    leaf.sum += p.cast<double>();
    ++leaf.count;
  }
  std::sort(leaves.begin(), leaves.end(),
            [](const Leaf& a, const Leaf& b) { return a.order < b.order; });
  for (Leaf& leaf : leaves) {
    const Eigen::Vector3d c = leaf.sum / static_cast<double>(leaf.count);
    const octomap::point3d centroid(c.x(), c.y(), c.z());
    leaf.ray_end = leaf.occupied()
                       ? centroid
                       : sensor + (centroid - sensor).normalized() * static_cast<float>(max_range);
  }
  KeyBits free;
  octomap::KeyRay ray;
  for (const Leaf& leaf : leaves) {
    if (!tree.computeRayKeys(sensor, leaf.ray_end, ray)) continue;
    for (const octomap::OcTreeKey& key : ray) free.set(key);
  }
  for (const Leaf& leaf : leaves)  // occupied wins, as in OctoMap's computeUpdate()
    if (leaf.occupied()) free.clear(leaf.key);
  // Each known leaf is updated once from unknown: a free leaf gets the miss log-odds, an
  // occupied one the hit log-odds.
  const std::vector<std::uint64_t> free_codes = free.morton_codes();
  std::vector<std::uint64_t> known;
  known.reserve(free_codes.size() + leaves.size());
  auto next_free = free_codes.begin();
  for (const Leaf& leaf : leaves) {
    if (!leaf.occupied()) continue;
    const std::uint64_t code = leaf.order;
    for (; next_free != free_codes.end() && *next_free < code; ++next_free)
      known.push_back(*next_free << 1);
    known.push_back(code << 1 | 1);
  }
  for (; next_free != free_codes.end(); ++next_free) known.push_back(*next_free << 1);
  tree.build(known);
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
